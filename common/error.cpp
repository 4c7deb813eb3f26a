#include "common/error.h"

#include <filesystem>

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

void require_regular_file(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    switch (status.type()) {
        case fs::file_type::regular: return;
        case fs::file_type::not_found: fail(path, "", "cannot open the file: no such file");
        case fs::file_type::directory: fail(path, "", "expected a file, found a directory");
        case fs::file_type::none: fail(path, "", "cannot open the file: " + ec.message());
        default: fail(path, "", "expected a regular file, found a device, pipe or socket");
    }
}

}  // namespace ptet
