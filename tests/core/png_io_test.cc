#include "handpose/core/png_io.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

using testing::TempDir;

cv::Mat PatternImage(int type) {
  cv::Mat image(37, 53, type);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256));
  return image;
}

class PngRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(PngRoundTrip, ReadsBackExactlyWhatWasWritten) {
  TempDir dir;
  const cv::Mat image = PatternImage(GetParam());
  WritePng(dir / "image.png", image);
  const cv::Mat read = ReadPng(dir / "image.png");
  ASSERT_EQ(read.type(), image.type());
  ASSERT_EQ(read.size(), image.size());
  EXPECT_EQ(cv::norm(read, image, cv::NORM_INF), 0);
}

INSTANTIATE_TEST_SUITE_P(AllLayouts, PngRoundTrip,
                         ::testing::Values(CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4));

TEST(PngIo, MissingFileNamesTheFile) {
  try {
    ReadPng("/nonexistent/frame.png");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/frame.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

TEST(PngIo, EmptyAndNonPngFilesAreRejected) {
  TempDir dir;
  testing::WriteBytes(dir / "empty.png", "");
  testing::WriteBytes(dir / "text.png", "this is not an image at all");
  EXPECT_THROW(ReadPng(dir / "empty.png"), Error);
  try {
    ReadPng(dir / "text.png");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a PNG"), std::string::npos) << e.what();
  }
}

TEST(PngIo, EveryTruncationIsAnErrorNotGarbage) {
  TempDir dir;
  WritePng(dir / "full.png", PatternImage(CV_16UC1));
  const std::size_t size = ReadFileBytes(dir / "full.png").size();
  // Cut inside the signature, the header, the image data and just before the end chunk.
  for (std::size_t cut : {std::size_t{4}, std::size_t{20}, std::size_t{60}, size / 2, size - 13, size - 1}) {
    testing::WriteTruncatedCopy(dir / "full.png", dir / "cut.png", cut);
    EXPECT_THROW(ReadPng(dir / "cut.png"), Error) << "cut at " << cut << " of " << size;
  }
}

TEST(PngIo, CorruptedImageDataIsAnError) {
  TempDir dir;
  WritePng(dir / "full.png", PatternImage(CV_8UC3));
  std::string bytes = ReadFileText(dir / "full.png");
  for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 16; ++i) bytes[i] = static_cast<char>(~bytes[i]);
  testing::WriteBytes(dir / "bad.png", bytes);
  EXPECT_THROW(ReadPng(dir / "bad.png"), Error);
}

TEST(PngIo, RefusesImagesPngCannotHold) {
  TempDir dir;
  EXPECT_THROW(WritePng(dir / "a.png", cv::Mat()), Error);
  EXPECT_THROW(WritePng(dir / "b.png", cv::Mat(4, 4, CV_32FC1, cv::Scalar(1))), Error);
  EXPECT_THROW(WritePng(dir / "c.png", cv::Mat(4, 4, CV_8UC2, cv::Scalar(1))), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "a.png"));
}

}  // namespace
}  // namespace handpose
