// The message of a JSON library exception without its "[json.exception.<kind>.<id>] " prefix, for the
// one-line errors that name a file: "parse error at line 3, column 8: ...".
#pragma once

#include <exception>
#include <string>

namespace handpose {

std::string JsonErrorText(const std::exception& error);

}  // namespace handpose
