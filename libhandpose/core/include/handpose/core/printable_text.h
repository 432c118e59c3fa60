// Text made safe for a one-line message: control bytes (new lines among them) and bytes that are not
// valid UTF-8 become \xNN, so a message that quotes a damaged file ('\x89PNG' is not a number) stays
// one readable line on any terminal. Valid UTF-8 and printable ASCII pass unchanged, so applying it
// twice changes nothing more.
#pragma once

#include <string>
#include <string_view>

namespace handpose {

std::string PrintableText(std::string_view text);

}  // namespace handpose
