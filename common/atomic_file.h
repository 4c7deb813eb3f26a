#pragma once
// Output files that appear under their real name only when complete: everything is written
// to a temporary name in the target folder and renamed by commit(). If the object is
// destroyed without commit() (an exception on the way), the temporary file is removed, so a
// failed run never leaves a partial file behind.
#include <string>
#include <memory>
#include <vector>

namespace ptet {

class AtomicFile {
public:
    explicit AtomicFile(std::string final_path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // Where to write: a fresh name beside the final one.
    const std::string& temp_path() const { return temp_path_; }
    const std::string& final_path() const { return final_path_; }

    // Renames the temporary file over the final path. Throws ptet::Error on failure.
    void commit();

private:
    std::string final_path_;
    std::string temp_path_;
    bool committed_ = false;
};

// Several files that belong together (TetGen's .node/.ele/.face): all are renamed only
// after every one was written.
class AtomicFileSet {
public:
    AtomicFile& add(std::string final_path);
    void commit_all();

private:
    std::vector<std::unique_ptr<AtomicFile>> files_;
};

}  // namespace ptet
