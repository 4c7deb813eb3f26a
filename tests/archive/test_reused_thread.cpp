// run_on_other_thread (common/reused_thread.h): work runs on another thread, its exceptions come
// back, it is waited for on destruction, never waits behind other work, and threads are reused.
// run_on_both_threads: both threads share the pieces, and either one's exception comes back.
// run_alongside: the other part on another thread, or after this one when no thread is to be had.
#include "common/reused_thread.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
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

TEST_CASE("work on both threads shares its pieces, and either thread's exception comes back", "[common][threads]") {
    std::atomic<int> next{0};
    std::vector<int> done(200, 0);
    std::mutex m;
    std::set<std::thread::id> threads;
    run_on_both_threads([&] {
        for (int i = next.fetch_add(1); i < 200; i = next.fetch_add(1)) {
            done[static_cast<std::size_t>(i)] += 1;
            std::this_thread::sleep_for(std::chrono::microseconds(200));
            const std::lock_guard<std::mutex> lock(m);
            threads.insert(std::this_thread::get_id());
        }
    });
    CHECK(std::count(done.begin(), done.end(), 1) == 200);
    CHECK(threads.size() == 2);
    CHECK(threads.count(std::this_thread::get_id()) == 1);

    const std::thread::id caller = std::this_thread::get_id();
    CHECK_THROWS_WITH(run_on_both_threads([&] {
                          if (std::this_thread::get_id() != caller) throw std::runtime_error("from the other thread");
                      }),
                      "from the other thread");
    CHECK_THROWS_WITH(run_on_both_threads([&] {
                          if (std::this_thread::get_id() == caller) throw std::runtime_error("from this thread");
                      }),
                      "from this thread");
}

TEST_CASE("work alongside runs on another thread, or after this thread's part when none is to be had", "[common][threads]") {
    const std::thread::id caller = std::this_thread::get_id();
    for (const bool refused : {false, true}) {
        INFO((refused ? "no other thread to be had" : "another thread"));
        refuse_other_threads(refused);
        std::vector<std::string> order;
        std::mutex m;
        std::thread::id there_on;
        try {
            run_alongside(
                [&] {
                    there_on = std::this_thread::get_id();
                    const std::lock_guard<std::mutex> lock(m);
                    order.push_back("there");
                },
                [&] {
                    const std::lock_guard<std::mutex> lock(m);
                    order.push_back("here");
                });
            CHECK_THROWS_WITH(run_alongside([] { throw std::runtime_error("there"); }, [] {}), "there");
            CHECK_THROWS_WITH(run_alongside([] {}, [] { throw std::runtime_error("here"); }), "here");
            if (refused) CHECK_THROWS_AS(run_on_other_thread([] {}), std::system_error);
        } catch (...) {
            refuse_other_threads(false);
            throw;
        }
        refuse_other_threads(false);
        CHECK(order.size() == 2);
        if (refused) {
            CHECK(there_on == caller);
            CHECK(order == std::vector<std::string>{"here", "there"});
        } else {
            CHECK(there_on != caller);
        }
    }
}
