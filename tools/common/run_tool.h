// The frame every handpose tool runs in: CLI11 parses the options, the tool's body calls the library,
// and any failure becomes one line on stderr ("<tool>: error: <what>") and a non-zero exit status.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace handpose {

// Parses argv into app, then runs body. Returns the process exit status: 0 on success, 1 on an error
// thrown by body, 2 on bad options (CLI11's usual codes for --help and parse errors).
int RunTool(CLI::App& app, int argc, char** argv, const std::function<void()>& body);

}  // namespace handpose
