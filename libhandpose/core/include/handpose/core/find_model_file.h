// Where the trained models a tool or program runs with are found when no path is given. handpose ships
// a forest and a ConvNet in data/models/ (data/models/README.md is their card); a user points at other
// models with an explicit path or a folder of their own. The places, in order:
//   1. the explicit path, when one is given (it must exist);
//   2. $HANDPOSE_MODEL_DIR/<name>, when the variable is set (it must hold the file);
//   3. <prefix>/share/handpose/models/<name>, where `cmake --install` puts data/models/;
//   4. the source tree's data/models/<name> (a build that was never installed).
// A model found nowhere is one error line naming every place looked in.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace handpose {

// The shipped models' file names.
inline constexpr std::string_view kDefaultForestFile = "forest.bin";
inline constexpr std::string_view kDefaultConvNetFile = "convnet.bin";

// The folders of places 2-4 above, in order (2 only when HANDPOSE_MODEL_DIR is set).
std::vector<std::filesystem::path> ModelSearchFolders();

// The file to load: explicit_path when it is not empty, else name in the first folder of
// ModelSearchFolders() that holds it. what names the model in errors ("forest", "ConvNet"). Throws
// Error: "no <what> file: <explicit> does not exist" or "no <what> model <name> in A, B or C (give its
// path or set HANDPOSE_MODEL_DIR)"; HANDPOSE_MODEL_DIR set but without the file is an error too,
// so a typo in it does not silently fall back to the shipped model.
std::filesystem::path FindModelFile(std::string_view name, std::string_view what, const std::string& explicit_path = "");

}  // namespace handpose
