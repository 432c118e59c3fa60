// The frame every handpose tool runs in: CLI11 parses the options, the tool's body calls the library,
// and any failure becomes one line on stderr ("<tool>: error: <what>") and a non-zero exit status.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace handpose {

// Parses argv into app, then runs body. Returns the process exit status: 0 on success and after
// --help, 1 on bad options or an error thrown by body. A bad option is one line naming it, in place of
// CLI11's two (its message and "Run with --help for more information.").
int RunTool(CLI::App& app, int argc, char** argv, const std::function<void()>& body);

}  // namespace handpose
