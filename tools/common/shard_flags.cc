#include "common/shard_flags.h"

#include <cstdio>

#include "common/option_checks.h"
#include "handpose/core/error.h"

namespace handpose {

ShardOptions::ShardOptions(CLI::App& app, const std::string& part_help, const std::string& merge_help) {
  auto* shard = app.add_option("--shard", shard_, part_help)->capture_default_str();
  app.add_option("--merge-shards", merge_shards_, merge_help)->check(Count(1, 100000))->excludes(shard);
}

ShardFlags ShardOptions::Parse() const {
  ShardFlags flags;
  if (merge_shards_ > 0) {
    flags.shards = merge_shards_;
    flags.merge = true;
    return flags;
  }
  int parsed = 0;
  if (std::sscanf(shard_.c_str(), "%d/%d%n", &flags.shard, &flags.shards, &parsed) != 2 ||
      parsed != static_cast<int>(shard_.size()) || flags.shard < 1 || flags.shard > flags.shards) {
    throw Error("--shard must be k/N with 1 <= k <= N, e.g. 2/4, not \"" + shard_ + "\"");
  }
  return flags;
}

}  // namespace handpose
