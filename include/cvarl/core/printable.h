// Text from an input file, made safe for a one-line error message: bytes
// that are not printable ASCII (control characters, invalid or non-ASCII
// UTF-8) become \xNN escapes, and long text is cut with "...", so a message
// that quotes a bad field stays one readable line whatever the file holds.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace cvarl {

// `text` with every byte outside 0x20..0x7e written as \xNN, at most
// `max_chars` input bytes kept (then "..." is appended).
std::string printable(std::string_view text, std::size_t max_chars = 60);

// True when `text` is well-formed UTF-8 (no overlong forms, no surrogates,
// nothing above U+10FFFF).
bool valid_utf8(std::string_view text);

}  // namespace cvarl
