#pragma once

#include <string>
#include <vector>

namespace rteb::sim {

/// A JSON number with 6 significant digits; `null` for NaN and infinities (JSON has neither).
std::string JsonNumber(double v);

/// A JSON string literal: quotes and backslashes escaped, a newline as \n, other control
/// characters dropped.
std::string JsonString(const std::string& s);

/// Splits at every `sep`; empty parts are kept, a trailing separator included ("a," gives
/// "a" and ""), so that a caller can reject them.
std::vector<std::string> SplitList(const std::string& s, char sep);

}  // namespace rteb::sim
