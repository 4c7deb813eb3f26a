// The simplifier's heap (simplify/quaternary_heap.h): mixed pushes and pops give the same
// sequence as std::priority_queue, and make_heap builds a heap from any order.
#include "simplify/quaternary_heap.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <functional>
#include <queue>
#include <random>
#include <vector>

namespace ptet {

namespace {

template <class Less>
std::vector<int> pop_all(std::vector<int> heap, Less less) {
    std::vector<int> out;
    while (!heap.empty()) {
        quaternary_pop_heap(heap.begin(), heap.end(), less);
        out.push_back(heap.back());
        heap.pop_back();
    }
    return out;
}

}  // namespace

TEST_CASE("the quaternary heap pops what a priority queue pops") {
    std::mt19937 random(7);
    for (const int range : {5, 1000}) {  // many ties, then few
        std::vector<int> heap;
        std::priority_queue<int, std::vector<int>, std::greater<int>> expected;
        std::vector<int> popped, expected_popped;
        for (int step = 0; step < 20000; ++step) {
            if (random() % 3 != 0 || heap.empty()) {
                const int value = static_cast<int>(random() % range);
                heap.push_back(value);
                quaternary_push_heap(heap.begin(), heap.end(), std::greater<int>{});
                expected.push(value);
            } else {
                REQUIRE(heap.front() == expected.top());
                quaternary_pop_heap(heap.begin(), heap.end(), std::greater<int>{});
                popped.push_back(heap.back());
                heap.pop_back();
                expected_popped.push_back(expected.top());
                expected.pop();
            }
        }
        CHECK(popped == expected_popped);
        INFO("range " << range << ", " << heap.size() << " left");
        while (!expected.empty()) {
            expected_popped.push_back(expected.top());
            expected.pop();
        }
        const std::vector<int> rest = pop_all(heap, std::greater<int>{});
        CHECK(std::vector<int>(expected_popped.end() - static_cast<std::ptrdiff_t>(rest.size()), expected_popped.end()) == rest);
    }
}

TEST_CASE("quaternary make_heap orders any input") {
    std::mt19937 random(11);
    for (const std::size_t size : {0, 1, 2, 4, 5, 6, 17, 21, 1000}) {
        std::vector<int> values(size);
        for (auto& v : values) v = static_cast<int>(random() % 100);
        std::vector<int> heap = values;
        quaternary_make_heap(heap.begin(), heap.end(), std::less<int>{});
        std::sort(values.begin(), values.end(), std::greater<int>{});
        INFO("size " << size);
        CHECK(pop_all(heap, std::less<int>{}) == values);
    }
}

}  // namespace ptet
