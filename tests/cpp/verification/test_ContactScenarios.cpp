// The benchmark's DEM-like warm turns (scenario::demTurn) against the decades warm_angles.py measured:
// median in [1e-6, 1e-5) rad, 1.1 % above 1e-3, none outside [1e-9, 1e-1).
#include "verification/ContactScenarios.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace pe {
namespace {

TEST(ContactScenarios, DemTurnsFollowTheMeasuredDecades) {
    std::mt19937_64 rng(5);
    std::vector<Real> t;
    for (int i = 0; i < 200000; ++i)
        t.push_back(scenario::demTurn(rng));
    std::sort(t.begin(), t.end());
    const Real median = t[t.size() / 2];
    EXPECT_GE(median, 1e-6);
    EXPECT_LT(median, 1e-5);
    const double above = double(t.end() - std::upper_bound(t.begin(), t.end(), 1e-3)) / t.size();
    EXPECT_NEAR(above, 0.0112, 0.002);
    EXPECT_GE(t.front(), 1e-9);
    EXPECT_LT(t.back(), 1e-1);
}

} // namespace
} // namespace pe
