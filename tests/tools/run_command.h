// Runs a built tool as a user would and captures what it printed.
#pragma once

#include <string>

namespace handpose::testing {

struct CommandResult {
  int exit_code = -1;
  std::string stdout_text;
  std::string stderr_text;
};

// Runs `<tool dir>/<tool> <arguments>` through the shell (arguments are passed as written).
CommandResult RunTool(const std::string& tool, const std::string& arguments);

}  // namespace handpose::testing
