#pragma once
// Measuring one method of the benchmark: wall time, and memory in a forked child so that
// every method's peak is its own (no allocator state or high-water mark left by another).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace ptet::bench {

class Stopwatch {
public:
    Stopwatch() : start_(std::chrono::steady_clock::now()) {}
    double ms() const {
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
    }

private:
    std::chrono::steady_clock::time_point start_;
};

// The median of a set of timings (the mean of the middle two for an even count; NaN for none).
inline double median(std::vector<double> v) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// This process's resident set now and its high-water mark, in bytes (/proc/self/status).
std::uint64_t current_rss_bytes();
std::uint64_t peak_rss_bytes();
// Resets the high-water mark to the current resident set (/proc/self/clear_refs, "5"), so that
// a following peak_rss_bytes() measures only what comes after. Returns false if unsupported.
bool reset_peak_rss();

// Memory of one measured step: the resident set when it started and the high-water mark
// reached during it (after reset_peak_rss), in bytes.
struct MemoryFigures {
    double rss_start = 0;
    double rss_peak = 0;
    double growth() const { return rss_peak > rss_start ? rss_peak - rss_start : 0.0; }
};

// Runs `body` in a forked child that fills a trivially copyable `Result` and sends it back
// through a pipe. Returns false (with `error` set) if the child crashed, was killed or sent
// nothing; `child_maxrss_bytes` receives the child's ru_maxrss.
template <class Result>
bool run_in_child(const std::function<void(Result&)>& body, Result& result, std::string& error,
                  double& child_maxrss_bytes);

// The type-erased implementation behind run_in_child.
bool run_in_child_bytes(const std::function<void(void*)>& body, void* result, std::size_t size,
                        std::string& error, double& child_maxrss_bytes);

template <class Result>
bool run_in_child(const std::function<void(Result&)>& body, Result& result, std::string& error,
                  double& child_maxrss_bytes) {
    static_assert(std::is_trivially_copyable<Result>::value, "results cross a pipe as bytes");
    return run_in_child_bytes([&body](void* r) { body(*static_cast<Result*>(r)); }, &result, sizeof(Result), error,
                              child_maxrss_bytes);
}

// A fixed-size message that fits a trivially copyable result.
template <std::size_t N>
struct FixedText {
    char text[N] = {};
    void set(const std::string& s) {
        std::strncpy(text, s.c_str(), N - 1);
        text[N - 1] = 0;
    }
    std::string str() const { return text; }
};

}  // namespace ptet::bench
