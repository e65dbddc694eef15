#pragma once
// Timing helpers shared by the C++ contact benchmarks.
#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

namespace pe::bench {

// Time of one call of f [ns]: f repeated, the count quadrupled until a batch lasts over 20 us (or
// 4096 calls), so that the clock's resolution and the loop's cost do not count.
inline double nsPerCall(const std::function<void()>& f) {
    using clock = std::chrono::steady_clock;
    int reps = 1;
    for (;;) {
        const auto t0 = clock::now();
        for (int i = 0; i < reps; ++i)
            f();
        const double ns = std::chrono::duration<double, std::nano>(clock::now() - t0).count();
        if (ns > 2e4 || reps >= 1 << 12) return ns / reps;
        reps *= 4;
    }
}

// The upper median of v (0 for none).
inline double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

} // namespace pe::bench
