#pragma once
// The wall clock the engine and its bindings time their phases with.
#include <chrono>

namespace pe {

using WallClock = std::chrono::steady_clock;

// From a to b [s].
inline double seconds(WallClock::time_point a, WallClock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}

} // namespace pe
