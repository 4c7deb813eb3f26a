#pragma once
// The one exception type for anything that comes from outside the program: a file, an
// archive, a command-line value. Caller-contract violations are assertions instead.
#include <stdexcept>
#include <string>

namespace ptet {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// "FILE: PLACE: WHAT" -- the shape every message about bad input takes.
// PLACE is a line ("line 12"), an array or dataset name, or empty.
std::string describe_location(const std::string& file, const std::string& place,
                              const std::string& what);

[[noreturn]] void fail(const std::string& file, const std::string& place, const std::string& what);

// Throws unless `path` names a regular file (through links): a directory, a device such as
// /dev/zero or a pipe is refused by name before any reader opens it.
void require_regular_file(const std::string& path);

}  // namespace ptet
