// Runs a built tool as a user would and captures what it printed.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace handpose::testing {

struct CommandResult {
  int exit_code = -1;
  std::string stdout_text;
  std::string stderr_text;
};

// Runs `<tool dir>/<tool> <arguments>` through the shell (arguments are passed as written).
CommandResult RunTool(const std::string& tool, const std::string& arguments);

// Runs a shell command line, its stdin from /dev/null.
CommandResult RunShell(const std::string& command);

// Starts `<tool dir>/<tool>` with these arguments (no shell), its stdout and stderr into log and its
// stdin from /dev/null, and returns its process id at once (to be stopped with a signal, say).
pid_t StartTool(const std::string& tool, const std::vector<std::string>& arguments, const std::filesystem::path& log);
// Waits for a started tool to end: its exit code, or minus the signal that ended it.
int WaitForTool(pid_t pid);

}  // namespace handpose::testing
