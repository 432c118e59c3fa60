#include "handpose/render/render_thread.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/render/depth_renderer.h"
#include "testing/libhand_model.h"

namespace handpose {
namespace {

PoseCoefficients FrontPose() {
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose.segment<3>(coeff::kPositionX) << 10, -15, 520;
  pose[coeff::FingerKnuckleMid(2)] = -0.7;
  return pose;
}

TEST(RenderThread, RendersOnItsOwnContextWhatTheCallersContextRenders) {
  const EglContext context;
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  DepthRenderer here(context, testing::DefaultHandModel());
  const cv::Mat expected = here.Render(FrontPose(), 1.0, camera);
  RenderThread thread(context);
  cv::Mat rendered;
  thread.Run([&](const EglContext& thread_context) {
    EXPECT_NE(&thread_context, &context);
    DepthRenderer there(thread_context, testing::DefaultHandModel());
    rendered = there.Render(FrontPose(), 1.0, camera);
  });
  ASSERT_EQ(rendered.size(), expected.size());
  EXPECT_GT(cv::countNonZero(expected > 0), 1000);
  EXPECT_EQ(cv::norm(rendered, expected, cv::NORM_INF), 0.0);
  // The caller's context still works after the thread has drawn with its sibling.
  EXPECT_EQ(cv::norm(here.Render(FrontPose(), 1.0, camera), expected, cv::NORM_INF), 0.0);
}

TEST(RenderThread, RunsPostedJobsBesideTheCallerAndRethrowsTheirErrors) {
  const EglContext context;
  RenderThread thread(context);
  int runs = 0;
  const std::function<void(const EglContext&)> count = [&](const EglContext&) { ++runs; };
  for (int i = 0; i < 5; ++i) {
    thread.Post(count);
    thread.Wait();
  }
  EXPECT_EQ(runs, 5);
  const std::function<void(const EglContext&)> fail = [](const EglContext&) { throw Error("job failed on purpose"); };
  thread.Post(fail);
  EXPECT_THROW(thread.Post(count), Error) << "a second job before Wait";
  EXPECT_THROW(thread.Wait(), Error);
  thread.Run(count);  // the thread goes on after a failed job
  EXPECT_EQ(runs, 6);
  // Destroying a thread with a job in flight waits for it.
  auto pending = std::make_unique<RenderThread>(context);
  pending->Post(count);
  pending.reset();
  EXPECT_EQ(runs, 7);
}

}  // namespace
}  // namespace handpose
