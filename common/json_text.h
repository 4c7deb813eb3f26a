#pragma once
// Text pieces of the JSON that `ptet info`, `ptet stats` and the benchmarks print.
#include <string>

namespace ptet {

// `text` as a JSON string literal: quotes, backslashes and control characters escaped.
std::string json_quoted(const std::string& text);

}  // namespace ptet
