// The option checks of tools/command.h: CLI11 validators whose messages name what was expected.
#include "tools/command.h"

#include <cmath>
#include <cstdlib>

namespace ptet::tools {

namespace {

// The option's text as a number, or NaN if it is none (CLI11 converts it afterwards).
double number_in(const std::string& text) {
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    return end != text.c_str() && *end == '\0' ? x : std::nan("");
}

}  // namespace

const CLI::Validator& non_negative() {
    static const CLI::Validator check(
        [](std::string& text) -> std::string {
            const double x = number_in(text);
            return x >= 0 ? std::string() : "expected a number of 0 or more, found " + text;
        },
        "NUMBER >= 0");
    return check;
}

const CLI::Validator& fraction_above_0() {
    static const CLI::Validator check(
        [](std::string& text) -> std::string {
            const double x = number_in(text);
            return x > 0 && x <= 1 ? std::string() : "expected a fraction in (0, 1], found " + text;
        },
        "FRACTION in (0, 1]");
    return check;
}

CLI::Validator in_range(double lo, double hi) {
    const auto shown = [](double x) {
        std::string text = std::to_string(x);
        text.erase(text.find_last_not_of('0') + 1);  // 180.000000 -> 180.
        if (!text.empty() && text.back() == '.') text.pop_back();
        return text;
    };
    const std::string range = shown(lo) + " to " + shown(hi);
    return CLI::Validator(
        [lo, hi, range](std::string& text) -> std::string {
            const double x = number_in(text);
            return x >= lo && x <= hi ? std::string() : "expected a number from " + range + ", found " + text;
        },
        "NUMBER from " + range);
}

}  // namespace ptet::tools
