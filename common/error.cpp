#include "common/error.h"

namespace ptet {

std::string describe_location(const std::string& file, const std::string& place,
                              const std::string& what) {
    std::string message = file;
    if (!place.empty()) message += ": " + place;
    message += ": " + what;
    return message;
}

void fail(const std::string& file, const std::string& place, const std::string& what) {
    throw Error(describe_location(file, place, what));
}

}  // namespace ptet
