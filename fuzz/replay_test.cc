// A harness's committed inputs, run through it in every build: fuzz/corpus/<harness>/ holds its seeds
// and, named finding-*, the inputs of fixed findings. Linked with one harness in place of libFuzzer's
// main when HANDPOSE_FUZZ is off, so that the normal test suite holds every finding fixed.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

TEST(FuzzReplay, EveryCommittedInputIsReadOrRejectedInOneLine) {
  int replayed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(HANDPOSE_FUZZ_CORPUS)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(entry.path().string());
    LLVMFuzzerTestOneInput(bytes.data(), bytes.size());  // a broken contract aborts
    ++replayed;
  }
  EXPECT_GT(replayed, 0) << "no committed inputs in " << HANDPOSE_FUZZ_CORPUS;
}

}  // namespace
