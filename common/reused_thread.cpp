#include "common/reused_thread.h"

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

namespace ptet {

namespace {

struct Task {
    std::function<void()> work;
    std::promise<void> done;
};

struct ThreadPool {
    std::mutex mutex;
    std::condition_variable work_ready;
    std::deque<Task> queued;
    // Threads waiting for work that no queued task has been promised to: each call takes one,
    // or starts a thread, so that the queue never holds more tasks than threads wait for it.
    std::size_t idle = 0;
    std::size_t started = 0;
};

std::atomic<bool> threads_refused{false};

// Never destroyed: its threads wait on it until the process ends.
ThreadPool& pool() {
    static ThreadPool* p = new ThreadPool;
    return *p;
}

void serve(ThreadPool& p) {
    std::unique_lock<std::mutex> lock(p.mutex);
    for (;;) {
        p.work_ready.wait(lock, [&] { return !p.queued.empty(); });
        Task task = std::move(p.queued.front());
        p.queued.pop_front();
        lock.unlock();
        std::exception_ptr failed;
        try {
            task.work();
        } catch (...) {
            failed = std::current_exception();
        }
        task.work = nullptr;  // its captures go before the caller hears the work is done
        // Idle again before the caller hears it: work handed out after this one's end finds
        // this thread.
        lock.lock();
        ++p.idle;
        lock.unlock();
        if (failed) {
            task.done.set_exception(failed);
        } else {
            task.done.set_value();
        }
        lock.lock();
    }
}

}  // namespace

OtherThreadTask run_on_other_thread(std::function<void()> work) {
    if (threads_refused.load(std::memory_order_relaxed)) {
        throw std::system_error(EAGAIN, std::generic_category(), "no other thread (refused)");
    }
    Task task{std::move(work), {}};
    std::future<void> done = task.done.get_future();
    ThreadPool& p = pool();
    {
        const std::lock_guard<std::mutex> lock(p.mutex);
        if (p.idle > 0) {
            --p.idle;
        } else {
            std::thread(serve, std::ref(p)).detach();  // throws before anything is queued
            ++p.started;
        }
        p.queued.push_back(std::move(task));
    }
    p.work_ready.notify_one();
    return OtherThreadTask(std::move(done));
}

void run_on_both_threads(const std::function<void()>& work) {
    OtherThreadTask other;
    try {
        other = run_on_other_thread(work);
    } catch (const std::system_error&) {
        // No thread to be had: this one does all of it.
    }
    std::exception_ptr failed;
    try {
        work();
    } catch (...) {
        failed = std::current_exception();
    }
    if (other.valid()) {
        try {
            other.get();
        } catch (...) {
            if (!failed) failed = std::current_exception();
        }
    }
    if (failed) std::rethrow_exception(failed);
}

void run_alongside(const std::function<void()>& there, const std::function<void()>& here) {
    OtherThreadTask other;
    bool in_turn = false;
    try {
        other = run_on_other_thread(there);
    } catch (const std::system_error&) {
        in_turn = true;  // no thread to be had: `there` after `here`, on this one
    }
    here();  // on an exception, `other` is still waited for as it goes
    if (in_turn) there();
    if (other.valid()) other.get();
}

void refuse_other_threads(bool refused) { threads_refused.store(refused, std::memory_order_relaxed); }

std::size_t other_threads_started() {
    ThreadPool& p = pool();
    const std::lock_guard<std::mutex> lock(p.mutex);
    return p.started;
}

}  // namespace ptet
