// The flags of the long jobs that split into shards, e.g. as the tasks of a Slurm array job
// (scripts/slurm/, docs/cluster.md): --shard k/N runs part k of N, and --merge-shards N joins the N
// parts' outputs once they are all there, refusing with the shards that are not. A tool that shards
// writes its whole-job outputs (summary files, reports, pictures) only in a run that covers all of
// the job: one without --shard, or the merge.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace handpose {

// Which part of a job a run is.
struct ShardFlags {
  int shard = 1;          // 1-based, of `shards`
  int shards = 1;
  bool merge = false;     // --merge-shards: join `shards` parts, run none of them
  bool covers_all() const { return merge || shards == 1; }
};

// Adds --shard (part_help says what a part is) and --merge-shards to app; Parse reads them after
// parsing.
class ShardOptions {
 public:
  ShardOptions(CLI::App& app, const std::string& part_help, const std::string& merge_help);
  // Throws a one-line error on a --shard that is not k/N with 1 <= k <= N.
  ShardFlags Parse() const;

 private:
  std::string shard_ = "1/1";
  int merge_shards_ = 0;
};

}  // namespace handpose
