// The long-running tools' small jobs, shared by the tests that interrupt them (killed at random,
// the disk filled up): the jobs' inputs and arguments, which of their outputs are whole, and the
// comparison of a resumed run's outputs with an uninterrupted run's.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace handpose::testing {

// The four long jobs: synth, train-forest, fit-dataset and train-convnet.
const std::vector<std::string>& LongJobTools();

// The arguments of tool's job: it reads from inputs (MakeLongJobInputs) and writes everything under out.
std::vector<std::string> LongJobArguments(const std::string& tool, const std::filesystem::path& inputs,
                                          const std::filesystem::path& out);

// Tool's inputs under dir: data/ (a 4-frame 2-camera sequence of 2 users) and val/ (2 frames); none
// for synth. Check with ASSERT_NO_FATAL_FAILURE.
void MakeLongJobInputs(const std::string& tool, const std::filesystem::path& dir);

// A parameterised test's name for a long job: the tool's name without its '-'.
std::string LongJobTestName(const ::testing::TestParamInfo<std::string>& info);

// WriteFileAtomically's temporaries (.NAME.tmp.…) and train-forest's training cache.
bool IsTemporary(const std::string& name);

// The files with final names (not temporaries) under folder, relative to it, in order.
std::vector<std::string> FinalFiles(const std::filesystem::path& folder);

// Why an output is not whole ("" when it is): every kind is read as the tools read it.
std::string WholeFileProblem(const std::filesystem::path& path);

// Expects the final files under run to be those under reference, byte for byte but for the fields of
// a report that are one run's timings or counts; context goes into every failure.
void ExpectSameOutputs(const std::string& tool, const std::filesystem::path& reference, const std::filesystem::path& run,
                       const std::string& context);

// Expects no temporary (IsTemporary) anywhere under folder; context goes into every failure.
void ExpectNoTemporaries(const std::filesystem::path& folder, const std::string& context);

}  // namespace handpose::testing
