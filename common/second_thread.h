#pragma once
// When a second thread is worth starting for work over a whole mesh: two cores and over
// 200,000 tets. A second thread costs about 0.8 MB of resident memory (its stack and its copy of
// every loaded library's thread-local storage; limiting malloc to one arena changes nothing): on
// a small mesh that is a tenth of the simplifier's heap, and the time it saves is tens of
// milliseconds. The simplifier and build_progressive() use the same rule.
#include <cstddef>
#include <thread>

namespace ptet {

inline bool second_thread_pays(std::size_t tets) {
    return std::thread::hardware_concurrency() > 1 && tets > 200000;
}

}  // namespace ptet
