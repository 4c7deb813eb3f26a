#include "common/atomic_file.h"

#include "common/error.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <signal.h>
#include <unistd.h>

namespace ptet {

namespace {

std::string temporary_name_for(const std::string& final_path) {
    static std::atomic<unsigned> counter{0};
    // Same folder as the target, so that rename() stays on one file system.
    return final_path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

// The files a signal removes: fixed storage, so that the handler only reads memory and calls
// unlink(), both async-signal-safe. A slot's path is written before it is marked held.
constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;
char held_paths[kSlots][kPathBytes];
std::atomic<bool> held[kSlots];
std::mutex slots_mutex;  // between threads taking and freeing slots; the handler takes none
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_held_files(int signal_number) {
    for (int i = 0; i < kSlots; ++i) {
        if (held[i].load(std::memory_order_acquire)) ::unlink(held_paths[i]);
    }
    // Ended by the signal itself, as without the handler.
    ::signal(signal_number, SIG_DFL);
    ::raise(signal_number);
}

void install_handlers() {
    static std::once_flag once;
    std::call_once(once, [] {
        struct sigaction action {};
        action.sa_handler = remove_held_files;
        sigemptyset(&action.sa_mask);
        for (int s : kSignals) {
            struct sigaction previous {};
            // A signal the caller ignores (a background job's SIGINT, nohup's SIGHUP) stays ignored.
            if (::sigaction(s, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN) continue;
            ::sigaction(s, &action, nullptr);
        }
    });
}

}  // namespace

RemovedOnSignal::RemovedOnSignal(const std::string& path) {
    if (path.size() >= kPathBytes) return;
    install_handlers();
    const std::lock_guard<std::mutex> lock(slots_mutex);
    for (int i = 0; i < kSlots; ++i) {
        if (held[i].load(std::memory_order_relaxed)) continue;
        std::memcpy(held_paths[i], path.c_str(), path.size() + 1);
        held[i].store(true, std::memory_order_release);
        slot_ = i;
        return;
    }
}

void RemovedOnSignal::release() {
    if (slot_ < 0) return;
    const std::lock_guard<std::mutex> lock(slots_mutex);
    held[slot_].store(false, std::memory_order_release);
    slot_ = -1;
}

AtomicFile::AtomicFile(std::string final_path)
    : final_path_(std::move(final_path)), temp_path_(temporary_name_for(final_path_)), removed_on_signal_(temp_path_) {}

AtomicFile::~AtomicFile() {
    if (!committed_) std::remove(temp_path_.c_str());
}

void AtomicFile::commit() {
    if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0) {
        fail(final_path_, "", std::string("cannot create the file: ") + std::strerror(errno));
    }
    // Released after the rename: a signal in between unlinks a name that no longer exists.
    removed_on_signal_.release();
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
