#include "handpose/render/egl_context.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <GLES3/gl32.h>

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

// Clears a 32x32 framebuffer of the current context to `blue` and reads a pixel's blue value back
// (255 scale): proof that the context draws. GL objects are made and deleted here.
int ClearAndReadBlue(float blue) {
  GLuint texture = 0, framebuffer = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, 32, 32);
  glGenFramebuffers(1, &framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  glClearColor(0.0f, 0.0f, blue, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  unsigned char pixel[4] = {0, 0, 0, 0};
  glReadPixels(3, 5, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, pixel);
  const bool failed = glGetError() != GL_NO_ERROR;
  glDeleteFramebuffers(1, &framebuffer);
  glDeleteTextures(1, &texture);
  return failed ? -1 : pixel[2];
}

// Two independent contexts open the same EGL display: closing one must leave the other working.
TEST(EglContext, ClosingOneContextLeavesAnotherWorking) {
  auto first = std::make_unique<EglContext>();
  const EglContext second;
  first.reset();
  second.MakeCurrent();
  EXPECT_EQ(ClearAndReadBlue(1.0f), 255);
  const EglContext third;  // and a context made after one was closed works too
  EXPECT_FALSE(third.renderer().empty());
}

// Threads of this process whose name starts with prefix (Linux names its threads in /proc).
int ThreadsNamed(const std::string& prefix) {
  int count = 0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream comm(task.path() / "comm");
    std::string name;
    if (std::getline(comm, name) && name.rfind(prefix, 0) == 0) ++count;
  }
  return count;
}

// llvmpipe's threaded rasteriser writes into a freed fence now and then (egl_context.h): a context
// must leave it without rasteriser threads unless the user asked for them.
TEST(EglContext, LlvmpipeDrawsWithoutRasteriserThreads) {
  const char* before = std::getenv("LP_NUM_THREADS");
  const bool user_choice = before != nullptr && std::string(before) != "0";
  EglContextOptions bad;
  bad.software_rasterizer_threads = -2;
  EXPECT_THROW(bad.Check(), Error);
  const EglContext context;
  ASSERT_NE(std::getenv("LP_NUM_THREADS"), nullptr);
  if (user_choice) GTEST_SKIP() << "LP_NUM_THREADS=" << before << " was set by the user";
  EXPECT_STREQ(std::getenv("LP_NUM_THREADS"), "0");
  if (context.renderer().find("llvmpipe") == std::string::npos) GTEST_SKIP() << "not llvmpipe: " << context.renderer();
  // Something drawn and read back: a threaded llvmpipe has started its rasteriser threads by now.
  EXPECT_EQ(ClearAndReadBlue(0.75f), 191);
  EXPECT_EQ(ThreadsNamed("llvmpipe"), 0);
}

}  // namespace
}  // namespace handpose
