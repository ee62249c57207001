#pragma once

// Text for the report's HTML: escaped for an element or attribute, percent-encoded for a data:
// link, numbers at a fixed precision.

#include <string>
#include <string_view>

namespace metapg {

// &, <, > and " as entities: safe in element text and in a double-quoted attribute.
std::string HtmlEscape(std::string_view text);

// Every byte but A-Z a-z 0-9 - _ . ~ as %XX (RFC 3986), for a data: URL.
std::string PercentEncode(std::string_view text);

// "%.*f".
std::string Fixed(double x, int digits = 4);

}  // namespace metapg
