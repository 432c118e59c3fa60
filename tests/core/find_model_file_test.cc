#include "handpose/core/find_model_file.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "handpose/core/error.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

// Sets HANDPOSE_MODEL_DIR for one test, and restores it after.
class ModelDirVariable {
 public:
  explicit ModelDirVariable(const std::string& value) {
    if (const char* old = std::getenv("HANDPOSE_MODEL_DIR")) old_ = old;
    had_ = std::getenv("HANDPOSE_MODEL_DIR") != nullptr;
    if (value.empty()) {
      unsetenv("HANDPOSE_MODEL_DIR");
    } else {
      setenv("HANDPOSE_MODEL_DIR", value.c_str(), 1);
    }
  }
  ~ModelDirVariable() {
    if (had_) {
      setenv("HANDPOSE_MODEL_DIR", old_.c_str(), 1);
    } else {
      unsetenv("HANDPOSE_MODEL_DIR");
    }
  }

 private:
  std::string old_;
  bool had_ = false;
};

std::string ErrorOf(std::string_view name, const std::string& explicit_path = "") {
  try {
    FindModelFile(name, "forest", explicit_path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(FindModelFile, AnExplicitPathComesFirstAndMustExist) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "mine.bin", "x");
  testing::WriteBytes(dir / "forest.bin", "x");
  const ModelDirVariable variable(dir.path().string());
  EXPECT_EQ(FindModelFile(kDefaultForestFile, "forest", (dir / "mine.bin").string()), dir / "mine.bin");
  const std::string error = ErrorOf(kDefaultForestFile, (dir / "absent.bin").string());
  EXPECT_NE(error.find("no forest file"), std::string::npos) << error;
  EXPECT_NE(error.find("absent.bin"), std::string::npos) << error;
}

TEST(FindModelFile, TheModelDirVariableComesBeforeTheShippedFolders) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "forest.bin", "x");
  const ModelDirVariable variable(dir.path().string());
  EXPECT_EQ(FindModelFile(kDefaultForestFile, "forest"), dir / "forest.bin");
  const std::vector<std::filesystem::path> folders = ModelSearchFolders();
  ASSERT_EQ(folders.size(), 3u);
  EXPECT_EQ(folders[0], dir.path());
  EXPECT_EQ(folders[2], testing::SourceDir() / "data" / "models");
  // Set but without the file: an error, not a silent fall back to the shipped model.
  const std::string error = ErrorOf(kDefaultConvNetFile);
  EXPECT_NE(error.find("HANDPOSE_MODEL_DIR=" + dir.path().string()), std::string::npos) << error;
  EXPECT_NE(error.find("convnet.bin"), std::string::npos) << error;
}

TEST(FindModelFile, WithoutTheVariableTheInstalledThenTheSourceFolder) {
  const ModelDirVariable variable("");
  const std::vector<std::filesystem::path> folders = ModelSearchFolders();
  ASSERT_EQ(folders.size(), 2u);
  EXPECT_NE(folders[0].string().find("share/handpose/models"), std::string::npos) << folders[0];
  EXPECT_EQ(folders[1], testing::SourceDir() / "data" / "models");
  // A model found nowhere names every place looked in.
  const std::string error = ErrorOf("no-such-model.bin");
  EXPECT_NE(error.find("no forest model no-such-model.bin in " + folders[0].string() + " or " + folders[1].string()),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("HANDPOSE_MODEL_DIR"), std::string::npos) << error;
  // The shipped models, where the source tree has them.
  if (!std::filesystem::exists(folders[1] / kDefaultForestFile)) GTEST_SKIP() << "data/models holds no forest.bin";
  const std::filesystem::path found = FindModelFile(kDefaultForestFile, "forest");
  EXPECT_TRUE(found == folders[0] / kDefaultForestFile || found == folders[1] / kDefaultForestFile) << found;
}

}  // namespace
}  // namespace handpose
