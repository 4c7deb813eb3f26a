#pragma once
// Work on another thread, as std::async(std::launch::async, work) runs it, but on a thread kept
// from an earlier call when one is idle. Starting a thread costs about 50 us on the machines of
// bench/ (its stack and every loaded library's thread-local storage are set up anew): as much as
// a tenth of extracting a small level, and a replay hands work to another thread per chunk.
// Each call gets a thread of its own, an idle one or a new one: work never waits for other work.
#include <cstddef>
#include <functional>
#include <future>
#include <system_error>

namespace ptet {

// The work, running. Waited for on destruction, as std::async's future is, so that work that
// refers to its caller's frame never outlives it.
class OtherThreadTask {
public:
    OtherThreadTask() = default;
    OtherThreadTask(OtherThreadTask&&) = default;
    OtherThreadTask& operator=(OtherThreadTask&& other) noexcept {
        wait();
        future_ = std::move(other.future_);
        return *this;
    }
    ~OtherThreadTask() { wait(); }
    bool valid() const { return future_.valid(); }
    // Waits for the work, then rethrows what it threw.
    void get() { future_.get(); }

private:
    friend OtherThreadTask run_on_other_thread(std::function<void()> work);
    explicit OtherThreadTask(std::future<void> future) : future_(std::move(future)) {}
    void wait() noexcept {
        if (future_.valid()) future_.wait();
    }
    std::future<void> future_;
};

// Throws std::system_error when no thread is idle and none can be started (a process limit);
// the work has then not started.
OtherThreadTask run_on_other_thread(std::function<void()> work);

// `work` on this thread and at once on another (work that shares its pieces out through a
// counter both take from), or on this thread alone when no other is to be had; returns when
// both are done, rethrowing an exception of either (this thread's first).
void run_on_both_threads(const std::function<void()>& work);

// `there` on another thread while `here` runs on this one, or, when no other thread is to be
// had, `there` after `here` on this one; returns when both are done, rethrowing an exception of
// either (this thread's first).
void run_alongside(const std::function<void()>& there, const std::function<void()>& here);

// While `refused`, run_on_other_thread throws std::system_error as under a process limit that
// allows no more threads: how tests reach the paths that do without a second thread.
void refuse_other_threads(bool refused);

// How many threads run_on_other_thread has started so far (for tests and diagnostics).
std::size_t other_threads_started();

}  // namespace ptet
