// Where tests find their inputs. Reference data made by others lives in ../shared/data beside the
// project and is read in place; a test that needs it calls SharedDataFile and skips with a clear
// message when it is absent:
//   const auto path = SharedDataFile("nyu/depth_1_0000001.png");
//   if (!path) GTEST_SKIP() << MissingSharedData("nyu/depth_1_0000001.png");
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace handpose::testing {

// ../shared/data (or the HANDPOSE_SHARED_DATA_DIR environment variable when set).
std::filesystem::path SharedDataDir();
// The path of a file under SharedDataDir(), or nullopt when it is not there.
std::optional<std::filesystem::path> SharedDataFile(const std::string& relative_path);
// The skip message for a missing shared file.
std::string MissingSharedData(const std::string& relative_path);

// The project's source and build trees.
std::filesystem::path SourceDir();
std::filesystem::path BinaryDir();

}  // namespace handpose::testing
