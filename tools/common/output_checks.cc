#include "common/output_checks.h"

#include <system_error>

#include "handpose/core/dataset_layout.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"

namespace handpose {
namespace {

std::filesystem::path Canonical(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path canonical = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  if (ec) return std::filesystem::absolute(path, ec).lexically_normal();
  return canonical;
}

bool SameFile(const std::filesystem::path& a, const std::filesystem::path& b) {
  if (Canonical(a) == Canonical(b)) return true;
  std::error_code ec;
  return std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec) && std::filesystem::equivalent(a, b, ec) && !ec;
}

// Whether path lies below folder (not equal to it).
bool Inside(const std::filesystem::path& path, const std::filesystem::path& folder) {
  const std::filesystem::path relative = Canonical(path).lexically_relative(Canonical(folder));
  return !relative.empty() && *relative.begin() != ".." && relative != ".";
}

// Whether path names one of a dataset's frame files or its joint_data.mat (core/dataset_layout.h); not
// cameras.json, which calibrate writes into the dataset it reads the depth of.
bool IsDatasetFileName(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  if (name == kJointDataFileName) return true;
  if (path.extension() != ".png") return false;
  for (const char* prefix : {"depth_", "rgb_", "synthdepth_", "mask_"}) {
    if (name.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

// A device, FIFO or socket (after symbolic links): written through, never replaced.
bool IsSpecial(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  return !ec && (std::filesystem::is_character_file(status) || std::filesystem::is_block_file(status) ||
                 std::filesystem::is_fifo(status) || std::filesystem::is_socket(status));
}

std::string Name(const FlagPath& flag_path) { return flag_path.flag + " " + flag_path.path.string(); }

}  // namespace

void CheckOutputsAreNotInputs(const std::vector<FlagPath>& outputs, const std::vector<FlagPath>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const FlagPath& output = outputs[i];
    if (output.path.empty() || IsSpecial(output.path)) continue;  // /dev/null may take several outputs
    for (const FlagPath& input : inputs) {
      std::error_code exists_ec;
      if (input.path.empty() || !std::filesystem::exists(input.path, exists_ec)) continue;  // a preset name
      if (SameFile(output.path, input.path)) {
        throw Error(Name(output) + " is the input " + Name(input) + ": the run would overwrite its input");
      }
      std::error_code ec;
      if (std::filesystem::is_regular_file(input.path, ec) && Inside(output.path, input.path)) {
        throw Error(Name(output) + " lies inside the input file " + Name(input));
      }
      if (std::filesystem::is_directory(input.path, ec) && IsDatasetFileName(output.path) &&
          std::filesystem::exists(output.path, ec) && Inside(output.path, input.path)) {
        throw Error(Name(output) + " is a file of the input dataset " + Name(input) + ": the run would overwrite it");
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (!outputs[j].path.empty() && SameFile(output.path, outputs[j].path)) {
        throw Error(Name(output) + " is also the output " + Name(outputs[j]) + ": one would overwrite the other");
      }
    }
  }
}

void CheckOutputs(const std::vector<FlagPath>& output_files, const std::vector<FlagPath>& inputs) {
  for (const FlagPath& output : output_files) {
    if (!output.path.empty()) CheckOutputPath(output.path);
  }
  CheckOutputsAreNotInputs(output_files, inputs);
}

void CheckOutputFolders(const std::vector<FlagPath>& folders) {
  for (const FlagPath& folder : folders) {
    if (folder.path.empty()) continue;
    std::error_code ec;
    if (std::filesystem::exists(folder.path, ec) && !std::filesystem::is_directory(folder.path, ec)) {
      throw Error(Name(folder) + ": is a file, expected a folder");
    }
    try {
      CheckOutputFolder(folder.path, folder.path);
    } catch (const Error& e) {
      throw Error(folder.flag + " " + e.what());
    }
  }
}

void RemoveDeadWritersTemporariesBeside(const std::vector<FlagPath>& output_files) {
  for (const FlagPath& output : output_files) {
    if (!output.path.empty()) RemoveDeadWritersTemporaries(std::filesystem::absolute(output.path).parent_path());
  }
}

}  // namespace handpose
