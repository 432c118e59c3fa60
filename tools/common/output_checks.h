// Checks of the tools' output paths, made before any work: every output can be written (it is not a
// folder, its folder can be made and written to), and no output is also one of the run's inputs (or
// another output), which the run would overwrite. Each failure is one line naming the paths.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace handpose {

// A path given to a flag ("--report", "labels.txt"). An empty path (an option left out) is skipped.
struct FlagPath {
  std::string flag;
  std::filesystem::path path;
};

// Throws Error naming both flags and paths where an output is the same file as an input or as another
// output (after symbolic links and "..", or a hard link to it), where an output lies inside an input
// file's place (an input file given as an output folder), or where an output is an existing file of a
// dataset (depth_*.png, rgb_*.png, mask_*.png, joint_data.mat) in an input folder. Inputs that do
// not exist (camera presets, options left out) are skipped.
void CheckOutputsAreNotInputs(const std::vector<FlagPath>& outputs, const std::vector<FlagPath>& inputs);

// CheckOutputPath on each output file (a folder is refused as such), then CheckOutputsAreNotInputs.
void CheckOutputs(const std::vector<FlagPath>& output_files, const std::vector<FlagPath>& inputs);

// Each output folder checked writable, or when missing, that it can be made (nothing is made): a file
// in its place, a read-only file system or no permission is one line naming the flag.
void CheckOutputFolders(const std::vector<FlagPath>& folders);

// RemoveDeadWritersTemporaries (core/file_io.h) on the folder of each output file: what writers killed
// mid-write left beside the outputs of an earlier run of a long job, which this run resumes.
void RemoveDeadWritersTemporariesBeside(const std::vector<FlagPath>& output_files);

}  // namespace handpose
