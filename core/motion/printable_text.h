// Text from a file, made safe to print in a terminal or show in the editor (issue 16).
//
// Control characters (C0 including NUL and ESC, and DEL) and bytes that are not valid UTF-8
// become "\xNN"; the C1 controls, the bidirectional overrides and the line separators (U+0080
// to U+009F, U+2028, U+2029, U+202A to U+202E, U+2066 to U+2069) become "\uNNNN". Everything else,
// printable ASCII and valid UTF-8, passes unchanged. The result is valid UTF-8 with no control
// character, so a message is never cut at a NUL and no escape sequence reaches the user's terminal.
// Escaping is idempotent.
#pragma once

#include <string>
#include <string_view>

namespace styleerd {

std::string printable_text(std::string_view bytes);

// Is text valid UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing past U+10FFFF)?
bool is_valid_utf8(std::string_view text);

}  // namespace styleerd
