#include "common/run_tool.h"

#include <algorithm>
#include <exception>
#include <iostream>
#include <string>

#include "handpose/core/printable_text.h"

namespace handpose {

int RunTool(CLI::App& app, int argc, char** argv, const std::function<void()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help (and CLI11's other successful exits) print as CLI11 prints them.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    std::cerr << app.get_name() << ": error: " << PrintableText(what) << std::endl;
    return 1;
  }
  try {
    body();
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << ": error: " << PrintableText(e.what()) << std::endl;
    return 1;
  }
  return 0;
}

}  // namespace handpose
