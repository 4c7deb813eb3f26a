// run_on_other_thread (common/reused_thread.h): work runs on another thread, its exceptions come
// back, it is waited for on destruction, never waits behind other work, and threads are reused.
#include "common/reused_thread.h"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace ptet;

TEST_CASE("work on a reused thread runs apart, rethrows and is waited for", "[common][threads]") {
    const std::thread::id caller = std::this_thread::get_id();
    std::thread::id ran_on;
    OtherThreadTask task = run_on_other_thread([&] { ran_on = std::this_thread::get_id(); });
    task.get();
    CHECK(ran_on != caller);

    OtherThreadTask failing = run_on_other_thread([] { throw std::runtime_error("from the work"); });
    CHECK_THROWS_WITH(failing.get(), "from the work");

    std::atomic<bool> finished{false};
    {
        OtherThreadTask slow = run_on_other_thread([&] {
            std::this_thread::sleep_for(std::chrono::milliseconds(30));
            finished = true;
        });
    }  // not got: the destructor waits
    CHECK(finished);
}

TEST_CASE("work on reused threads never waits for other work, and idle threads are taken again", "[common][threads]") {
    // Four pieces of work that can only end together: each waits until all four have started.
    constexpr int kWorks = 4;
    std::mutex mutex;
    std::condition_variable all_started;
    int started = 0;
    std::vector<OtherThreadTask> tasks;
    std::atomic<int> saw_all{0};
    for (int i = 0; i < kWorks; ++i) {
        tasks.push_back(run_on_other_thread([&] {
            std::unique_lock<std::mutex> lock(mutex);
            ++started;
            all_started.notify_all();
            if (all_started.wait_for(lock, std::chrono::seconds(20), [&] { return started == kWorks; })) ++saw_all;
        }));
    }
    for (auto& t : tasks) t.get();
    CHECK(saw_all == kWorks);

    // One piece after another: the thread that ran the last is idle again and takes the next.
    run_on_other_thread([] {}).get();
    const std::size_t before = other_threads_started();
    std::set<std::thread::id> ids;
    for (int i = 0; i < 20; ++i) run_on_other_thread([&] { ids.insert(std::this_thread::get_id()); }).get();
    CHECK(other_threads_started() == before);
    CHECK(!ids.empty());
}
