#include "handpose/render/egl_context.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "handpose/core/error.h"

namespace handpose {
namespace {

TEST(EglContext, OpensAHeadlessGles32Context) {
  const EglContext context;
  EXPECT_FALSE(context.renderer().empty());
  EXPECT_NE(context.version().find("OpenGL ES 3.2"), std::string::npos) << context.version();
  EXPECT_TRUE(context.platform() == "surfaceless" || context.platform() == "device");
  std::printf("EGL platform %s, renderer %s, %s\n", context.platform().c_str(), context.renderer().c_str(),
              context.version().c_str());
}

TEST(EglContext, SurfacelessCanBeForcedAndBadSettingsAreErrors) {
  EglContextOptions options;
  options.platform = EglPlatform::kSurfaceless;
  EXPECT_EQ(EglContext(options).platform(), "surfaceless");
  ::setenv("HANDPOSE_EGL_PLATFORM", "wayland", 1);
  EXPECT_THROW(EglContext(), Error);
  ::unsetenv("HANDPOSE_EGL_PLATFORM");
  options.device_index = -1;
  EXPECT_THROW(EglContext{options}, Error);
}

}  // namespace
}  // namespace handpose
