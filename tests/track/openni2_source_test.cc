// The OpenNI2 source needs a sensor or a recording to read frames; without either, what can be
// checked here is that opening a missing recording fails with a message naming it.
#include <gtest/gtest.h>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "testing/temp_dir.h"
#ifdef HANDPOSE_HAVE_OPENNI2
#include "handpose/track/openni2_source.h"
#endif

namespace handpose {
namespace {

TEST(OpenNi2Source, NamesAMissingRecording) {
#ifndef HANDPOSE_HAVE_OPENNI2
  GTEST_SKIP() << "built without OpenNI2 (Debian's libopenni2-dev was not found)";
#else
  testing::TempDir dir;
  OpenNi2SourceOptions options;
  options.uri = (dir / "missing.oni").string();
  try {
    OpenNi2Source source(options, NyuCameraIntrinsics());
    FAIL() << "opened a missing recording";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("missing.oni"), std::string::npos) << error.what();
  }
#endif
}

}  // namespace
}  // namespace handpose
