#include "tools/run_command.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>

#include "handpose/core/file_io.h"
#include "testing/temp_dir.h"

namespace handpose::testing {

CommandResult RunTool(const std::string& tool, const std::string& arguments) {
  TempDir dir;
  const std::string command = std::string(HANDPOSE_TOOL_DIR) + "/" + tool + " " + arguments + " >" +
                              (dir / "out").string() + " 2>" + (dir / "err").string() + " </dev/null";
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.stdout_text = ReadFileText(dir / "out");
  result.stderr_text = ReadFileText(dir / "err");
  return result;
}

}  // namespace handpose::testing
