#include "handpose/core/progress.h"

#include <gtest/gtest.h>

#include <sstream>

namespace handpose {
namespace {

int CountLines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

TEST(ProgressPrinter, PlainModeWritesAFewLinesAndAFinalOne) {
  std::ostringstream out;
  {
    ProgressPrinter progress("fitting", out, false);
    const ProgressCallback callback = progress.Callback();
    for (int i = 1; i <= 1000; ++i) callback(i, 1000);
  }
  const std::string text = out.str();
  EXPECT_LE(CountLines(text), 11) << text;
  EXPECT_GE(CountLines(text), 2) << text;
  EXPECT_NE(text.find("fitting 1000/1000 (100%)"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos) << "no carriage returns in logs";
}

TEST(ProgressPrinter, TerminalModeRedrawsOneLine) {
  std::ostringstream out;
  ProgressPrinter progress("training", out, true);
  progress.Update(5, 10);
  progress.Finish();
  progress.Finish();
  const std::string text = out.str();
  EXPECT_NE(text.find('\r'), std::string::npos);
  EXPECT_NE(text.find("[###"), std::string::npos) << text;
  EXPECT_EQ(CountLines(text), 1) << text;
}

}  // namespace
}  // namespace handpose
