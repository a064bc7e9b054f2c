// Small text helpers of the report: HTML escaping and base64.
#pragma once

#include <string>
#include <string_view>

namespace cvarl::report::internal {

// Escapes & < > " ' for HTML text and attribute values.
std::string html_escape(std::string_view s);

// Standard base64 (RFC 4648) with padding, no line breaks.
std::string base64_encode(std::string_view bytes);

}  // namespace cvarl::report::internal
