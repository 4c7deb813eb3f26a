#include "common/atomic_file.h"

#include "common/error.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <unistd.h>

namespace ptet {

namespace {
std::string temporary_name_for(const std::string& final_path) {
    static std::atomic<unsigned> counter{0};
    // Same folder as the target, so that rename() stays on one file system.
    return final_path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}
}  // namespace

AtomicFile::AtomicFile(std::string final_path)
    : final_path_(std::move(final_path)), temp_path_(temporary_name_for(final_path_)) {}

AtomicFile::~AtomicFile() {
    if (!committed_) std::remove(temp_path_.c_str());
}

void AtomicFile::commit() {
    if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0) {
        fail(final_path_, "", std::string("cannot create the file: ") + std::strerror(errno));
    }
    committed_ = true;
}

AtomicFile& AtomicFileSet::add(std::string final_path) {
    files_.push_back(std::make_unique<AtomicFile>(std::move(final_path)));
    return *files_.back();
}

void AtomicFileSet::commit_all() {
    for (auto& file : files_) file->commit();
}

}  // namespace ptet
