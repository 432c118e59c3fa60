#include "handpose/core/printable_text.h"

#include <gtest/gtest.h>

#include <string>

#include "handpose/core/error.h"

namespace handpose {
namespace {

TEST(PrintableText, EscapesControlBytesAndBrokenUtf8AndKeepsTheRest) {
  EXPECT_EQ(PrintableText("line 1: 'abc' is not a number"), "line 1: 'abc' is not a number");
  EXPECT_EQ(PrintableText("'\x89PNG\r\n\x1a\n'"), "'\\x89PNG\\x0D\\x0A\\x1A\\x0A'");
  EXPECT_EQ(PrintableText("caf\xC3\xA9 \xE2\x80\x94 ok"), "caf\xC3\xA9 \xE2\x80\x94 ok");  // valid UTF-8 stays
  EXPECT_EQ(PrintableText("\xC3"), "\\xC3");                                             // cut sequence
  EXPECT_EQ(PrintableText("\xC0\xAF"), "\\xC0\\xAF");                                    // overlong
  EXPECT_EQ(PrintableText("\xED\xA0\x80"), "\\xED\\xA0\\x80");                           // surrogate
  EXPECT_EQ(PrintableText(std::string("a\0b", 3)), "a\\x00b");
  const std::string once = PrintableText("\x01\xFF");
  EXPECT_EQ(PrintableText(once), once);
}

TEST(PrintableText, FileErrorsQuoteBytesOnOneLine) {
  try {
    ThrowFileError("poses.txt", "line 1: '\x89PNG\n' is not a finite number");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "poses.txt: line 1: '\\x89PNG\\x0A' is not a finite number");
  }
}

}  // namespace
}  // namespace handpose
