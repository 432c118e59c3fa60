// The message of the handpose::Error a call throws, for tests of what an error says:
//   EXPECT_NE(ErrorOf([&] { Merge(options); }).find("shard 2/3"), std::string::npos);
#pragma once

#include <functional>
#include <string>

#include "handpose/core/error.h"

namespace handpose::testing {

// What f throws as an Error, or "(no error)" when it returns.
inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace handpose::testing
