#pragma once
// Output files that appear under their real name only when complete: everything is written
// to a temporary name in the target folder and renamed by commit(). If the object is
// destroyed without commit() (an exception on the way), or the process is interrupted, the
// temporary file is removed, so a failed run never leaves a partial file behind.
#include <string>
#include <memory>
#include <vector>

namespace ptet {

// A file removed if the process is interrupted or terminated (SIGINT, SIGTERM, SIGHUP) while it
// is held: an output not yet complete. The signal then ends the process as it would have (exit
// status 128 + the signal). At most 64 files at once are covered, paths of at most 4095 bytes.
class RemovedOnSignal {
public:
    explicit RemovedOnSignal(const std::string& path);
    ~RemovedOnSignal() { release(); }
    RemovedOnSignal(const RemovedOnSignal&) = delete;
    RemovedOnSignal& operator=(const RemovedOnSignal&) = delete;
    // The file is complete (or already removed): a signal leaves it alone.
    void release();

private:
    int slot_ = -1;
};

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
    RemovedOnSignal removed_on_signal_;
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
