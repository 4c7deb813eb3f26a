// PackedList (simplify/packed_list.h): the vector operations the simplifier uses, growth while
// pushing one of its own values, deep copies, and memory given back on release.
#include "simplify/packed_list.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

namespace ptet {

TEST_CASE("a packed list behaves like a vector for what the simplifier does with it") {
    PackedList<int> list;
    CHECK(list.empty());
    CHECK(list.capacity() == 0);
    CHECK(list.begin() == list.end());

    std::vector<int> expected;
    for (int i = 0; i < 100; ++i) {
        list.push_back(i * 7 % 13);
        expected.push_back(i * 7 % 13);
    }
    REQUIRE(list.size() == expected.size());
    CHECK(std::equal(list.begin(), list.end(), expected.begin()));
    CHECK(list.back() == expected.back());

    // The remove_if idiom, and swap-with-last removal.
    const auto kept = std::remove_if(list.begin(), list.end(), [](int x) { return x % 2 == 0; });
    list.truncate(static_cast<std::size_t>(kept - list.begin()));
    expected.erase(std::remove_if(expected.begin(), expected.end(), [](int x) { return x % 2 == 0; }), expected.end());
    REQUIRE(list.size() == expected.size());
    CHECK(std::equal(list.begin(), list.end(), expected.begin()));
    list[0] = list.back();
    list.pop_back();
    CHECK(list.size() == expected.size() - 1);

    // Pushing one of its own values while it grows.
    PackedList<int> grow;
    grow.push_back(5);
    for (int i = 0; i < 20; ++i) grow.push_back(grow[0]);
    CHECK(std::all_of(grow.begin(), grow.end(), [](int x) { return x == 5; }));

    // Copies are deep, moves take the memory, release gives it back.
    PackedList<int> copy = grow;
    copy[0] = 9;
    CHECK(grow[0] == 5);
    PackedList<int> moved = std::move(copy);
    CHECK(copy.empty());
    CHECK(moved.size() == 21);
    CHECK(moved[0] == 9);
    moved.release();
    CHECK(moved.empty());
    CHECK(moved.capacity() == 0);
    moved.reserve(3);
    CHECK(moved.capacity() == 3);
    CHECK(moved.empty());
}

}  // namespace ptet
