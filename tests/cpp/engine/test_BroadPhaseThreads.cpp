// BroadPhase on a WorkerPool's threads: the same candidate list, and the same rebuild decisions, as
// on the calling thread alone, for enough bodies that every parallel loop (containment test, bucket
// search, per-body sorts) really runs in chunks; in open space with large bodies, and in a sheared
// cell.
#include "engine/BroadPhase.hpp"
#include "engine/WorkerPool.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace pe;

namespace {

// Boxes of size ~1 on a jittered lattice of spacing 1 (a packing: ~10 neighbours each), plus a few
// boxes of 20 (tested against every body in open space, or many grid cells in a cell).
std::vector<Aabb> packing(std::mt19937_64& rng, int n, const Matrix3r& map, bool large) {
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    const int side = int(std::ceil(std::cbrt(double(n))));
    std::vector<Aabb> boxes;
    for (int i = 0; i < n; ++i) {
        const Vector3r lattice(i % side, (i / side) % side, i / (side * side));
        const Vector3r c = map * (lattice + 0.2 * Vector3r(u(rng), u(rng), u(rng)));
        Vector3r half = 0.55 * Vector3r(1 + 0.3 * u(rng), 1 + 0.3 * u(rng), 1 + 0.3 * u(rng));
        if (large && i % 1500 == 7) half *= 20;
        boxes.push_back({c - half, c + half});
    }
    return boxes;
}

// Each box moved by a random displacement of about sigma.
void jiggle(std::mt19937_64& rng, std::vector<Aabb>& boxes, Real sigma) {
    std::normal_distribution<double> g;
    for (Aabb& b : boxes) {
        const Vector3r d = sigma * Vector3r(g(rng), g(rng), g(rng));
        b.min += d;
        b.max += d;
    }
}

// Runs the same updates on one thread and on `threads`, and compares every list and decision.
void expectSameOnThreads(const PeriodicCell* cell, int n, bool large, int threads) {
    std::mt19937_64 rng(42);
    const Matrix3r map = cell ? Matrix3r(cell->hSize / std::cbrt(double(n))) : Matrix3r::Identity();
    std::vector<Aabb> boxes = packing(rng, n, map, large);
    BroadPhase one(BroadPhase::Params{0.1}), many(BroadPhase::Params{0.1});
    one.setPeriodic(cell);
    many.setPeriodic(cell);
    WorkerPool pool(threads);
    many.setPool(&pool);
    long rebuilds = 0;
    for (int step = 0; step < 12; ++step) {
        const std::vector<CandidatePair> a = one.update(boxes);
        const std::vector<CandidatePair>& b = many.update(boxes);
        ASSERT_EQ(one.rebuiltLastStep(), many.rebuiltLastStep()) << "step " << step;
        ASSERT_TRUE(a == b) << "step " << step << ": " << a.size() << " pairs on one thread, " << b.size()
                            << " on " << threads;
        rebuilds += one.rebuiltLastStep();
        jiggle(rng, boxes, 0.02);
    }
    EXPECT_GT(one.stats().candidatePairs, std::size_t(3 * n)) << "not a packing: the test proves little";
    EXPECT_GT(rebuilds, 2) << "the margin was never used up: the containment test only said no";
    EXPECT_LT(rebuilds, 12) << "rebuilt at every step: the containment test only said yes";
}

} // namespace

TEST(BroadPhaseThreads, OpenSpaceWithLargeBodiesSameListOnAnyThreadCount) {
    for (int threads : {2, 3})
        expectSameOnThreads(nullptr, 6000, true, threads);
}

TEST(BroadPhaseThreads, ShearedCellSameListOnAnyThreadCount) {
    Matrix3r h;
    h << 1.0, 0.3, -0.1, //
        0.0, 0.95, 0.2,  //
        0.05, -0.1, 1.05;
    const PeriodicCell cell(20.0 * h);
    for (int threads : {2, 3})
        expectSameOnThreads(&cell, 6000, false, threads);
}
