// BroadPhase Verlet logic: as bodies move, turn (their boxes change size) and the cell deforms, no
// pair of overlapping tight boxes is ever missing from the candidate list; between rebuilds the
// list stays the same; a larger margin means fewer rebuilds.
#include "engine/BroadPhase.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <random>
#include <tuple>
#include <vector>

using namespace pe;

namespace {

using Key = std::tuple<int, int, int, int, int>;

std::vector<Key> keys(const std::vector<CandidatePair>& pairs) {
    std::vector<Key> k;
    for (const auto& p : pairs)
        k.emplace_back(p.id1, p.id2, p.cellDist[0], p.cellDist[1], p.cellDist[2]);
    return k;
}

bool boxesOverlap(const Aabb& a, const Aabb& b, const Vector3r& shiftB) {
    for (int k = 0; k < 3; ++k)
        if (a.max[k] < b.min[k] + shiftB[k] || b.max[k] + shiftB[k] < a.min[k]) return false;
    return true;
}

// O(N^2) reference on boxes inflated by margin; in a cell, shifts within +-1 of the difference of
// the bodies' periods (enough for boxes under half the cell).
std::vector<Key> bruteForce(const std::vector<Aabb>& boxes, Real margin, const PeriodicCell* cell) {
    const int n = int(boxes.size());
    std::vector<Aabb> b(n);
    std::vector<Eigen::Vector3i> q(n, Eigen::Vector3i::Zero());
    for (int i = 0; i < n; ++i) {
        b[i] = {boxes[i].min.array() - margin, boxes[i].max.array() + margin};
        if (cell) cell->wrapPt(0.5 * (boxes[i].min + boxes[i].max), q[i]);
    }
    std::vector<Key> out;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            if (!cell) {
                if (boxesOverlap(b[i], b[j], Vector3r::Zero())) out.emplace_back(i, j, 0, 0, 0);
                continue;
            }
            for (int x = -1; x <= 1; ++x)
                for (int y = -1; y <= 1; ++y)
                    for (int z = -1; z <= 1; ++z) {
                        const Eigen::Vector3i c = q[i] - q[j] + Eigen::Vector3i(x, y, z);
                        if (boxesOverlap(b[i], b[j], cell->intrShiftPos(c)))
                            out.emplace_back(i, j, c[0], c[1], c[2]);
                    }
        }
    std::sort(out.begin(), out.end());
    return out;
}

// Bodies as centres and half-sizes; a step moves each by a random small displacement, follows the
// cell's homogeneous deformation F (identity in open space), and changes each half-size by a small
// random factor, as a turning non-spherical body's box does.
struct Cloud {
    std::vector<Vector3r> centre, half, half0;
    std::mt19937_64 rng;

    Cloud(int n, const Matrix3r& domain, Real d, unsigned seed) : rng(seed) {
        std::uniform_real_distribution<double> u(0, 1);
        for (int i = 0; i < n; ++i) {
            centre.push_back(domain * Vector3r(u(rng), u(rng), u(rng)));
            half0.push_back(0.5 * d * Vector3r(0.6 + 0.8 * u(rng), 0.6 + 0.8 * u(rng), 0.6 + 0.8 * u(rng)));
        }
        half = half0;
    }
    void step(Real sigma, Real turn, const Matrix3r& F = Matrix3r::Identity()) {
        std::normal_distribution<double> g;
        for (std::size_t i = 0; i < centre.size(); ++i) {
            centre[i] = F * centre[i] + sigma * Vector3r(g(rng), g(rng), g(rng));
            for (int k = 0; k < 3; ++k)
                half[i][k] =
                    std::clamp(half[i][k] * (1 + turn * g(rng)), 0.7 * half0[i][k], 1.3 * half0[i][k]);
        }
    }
    std::vector<Aabb> boxes() const {
        std::vector<Aabb> b;
        for (std::size_t i = 0; i < centre.size(); ++i)
            b.push_back({centre[i] - half[i], centre[i] + half[i]});
        return b;
    }
};

// Runs `steps` updates and checks the Verlet guarantee at every one of them. The cell deforms by
// velGradDt per step; bodies follow it unless `bodiesFollowCell` is false (held in place).
void runAndCheck(Cloud& cloud, BroadPhase& bp, PeriodicCell* cell, const Matrix3r& velGradDt, int steps,
                 Real sigma, Real turn, bool bodiesFollowCell = true) {
    std::vector<Key> previous;
    long rebuilt = 0, kept = 0;
    for (int s = 0; s < steps; ++s) {
        const Matrix3r F = Matrix3r::Identity() + velGradDt;
        if (cell) cell->hSize = F * cell->hSize;
        cloud.step(sigma, turn, bodiesFollowCell ? F : Matrix3r::Identity());
        const auto boxes = cloud.boxes();
        const auto got = keys(bp.update(boxes));
        if (bp.rebuiltLastStep()) {
            ++rebuilt;
            ASSERT_EQ(got, bruteForce(boxes, bp.params().verletDist, cell)) << "step " << s;
        } else {
            ++kept;
            ASSERT_EQ(got, previous) << "the list changed without a rebuild at step " << s;
        }
        for (const Key& k : bruteForce(boxes, 0, cell))
            ASSERT_TRUE(std::binary_search(got.begin(), got.end(), k))
                << "missed touching pair " << std::get<0>(k) << "-" << std::get<1>(k) << " at step " << s;
        previous = got;
    }
    EXPECT_GT(rebuilt, 3) << "the margin was never used up: the test proves nothing";
    EXPECT_GT(kept, steps / 2) << "rebuilt nearly every step: the margin does nothing";
    EXPECT_EQ(bp.stats().rebuilds, rebuilt);
}

} // namespace

TEST(BroadPhaseVerlet, NoMissedPairInOpenSpace) {
    const int n = 500;
    Cloud cloud(n, Matrix3r::Identity() * std::cbrt(1.5 * n), 1, 21);
    BroadPhase bp(BroadPhase::Params{0.1});
    runAndCheck(cloud, bp, nullptr, Matrix3r::Zero(), 150, 0.01, 0.01);
}

TEST(BroadPhaseVerlet, NoMissedPairInShearedDeformingCell) {
    const int n = 300;
    Matrix3r h;
    h << 1.0, 0.3, 0.0, //
        0.0, 1.0, -0.2, //
        0.1, 0.0, 0.9;
    PeriodicCell cell(h * std::cbrt(1.5 * n));
    // Simple shear plus compression, 0.1 % per step: over 120 steps the cell moves images of
    // neighbours by ~1 body size, far beyond the margin, so the deformation term is exercised.
    Matrix3r velGradDt = Matrix3r::Zero();
    velGradDt(0, 2) = 1e-3;
    velGradDt(1, 1) = -3e-4;
    Cloud cloud(n, cell.hSize, 1, 22);
    BroadPhase bp(BroadPhase::Params{0.1});
    bp.setPeriodic(&cell);
    runAndCheck(cloud, bp, &cell, velGradDt, 120, 0.01, 0.01);
}

TEST(BroadPhaseVerlet, NoMissedPairWhenTheCellShearsUnderHeldBodies) {
    // Bodies stay put while the cell shears: no body leaves its stored box, yet images across the
    // faces slide by dH * cellDist. Only the cell-change term of the rebuild test sees that.
    const int n = 300;
    PeriodicCell cell(Matrix3r::Identity() * std::cbrt(1.5 * n));
    Matrix3r velGradDt = Matrix3r::Zero();
    velGradDt(0, 1) = 1e-3;
    velGradDt(2, 0) = -5e-4;
    Cloud cloud(n, cell.hSize, 1, 26);
    BroadPhase bp(BroadPhase::Params{0.1});
    bp.setPeriodic(&cell);
    runAndCheck(cloud, bp, &cell, velGradDt, 120, 0, 0, false);
}

TEST(BroadPhaseVerlet, BodiesFollowingTheCellDoNotRebuild) {
    // Pure homogeneous deformation: relative positions of neighbours change only by dH * shift,
    // tiny here, so one rebuild serves 100 steps even though raw positions move a lot.
    const int n = 400;
    PeriodicCell cell(Matrix3r::Identity() * std::cbrt(1.5 * n));
    Matrix3r velGradDt = Matrix3r::Zero();
    velGradDt(0, 1) = 2e-5;
    Cloud cloud(n, cell.hSize, 1, 23);
    for (auto& c : cloud.centre)
        c += cell.hSize * Vector3r(5, -7, 3); // bodies drifted far away
    BroadPhase bp(BroadPhase::Params{0.1});
    bp.setPeriodic(&cell);
    for (int s = 0; s < 100; ++s) {
        cell.hSize = (Matrix3r::Identity() + velGradDt) * cell.hSize;
        cloud.step(0, 0, Matrix3r::Identity() + velGradDt);
        const auto boxes = cloud.boxes();
        const auto got = keys(bp.update(boxes));
        if (s % 10 != 9) continue;
        for (const Key& k : bruteForce(boxes, 0, &cell))
            ASSERT_TRUE(std::binary_search(got.begin(), got.end(), k));
    }
    EXPECT_EQ(bp.stats().rebuilds, 1);
}

TEST(BroadPhaseVerlet, CellFlipRebuildsWithNewCellDist) {
    // The same lattice under another base (YADE's Cell::flipCell): a big change of hSize, so the
    // list is rebuilt and its cellDist refer to the new base vectors.
    const int n = 400;
    Matrix3r h = Matrix3r::Identity() * std::cbrt(1.5 * n);
    h(0, 1) = 0.45 * h(0, 0);
    PeriodicCell cell(h);
    Cloud cloud(n, h, 1, 24);
    BroadPhase bp(BroadPhase::Params{0.05});
    bp.setPeriodic(&cell);
    bp.update(cloud.boxes());
    cell.hSize.col(1) -= cell.hSize.col(0); // unimodular change of base: same periodic space
    const auto got = keys(bp.update(cloud.boxes()));
    EXPECT_TRUE(bp.rebuiltLastStep());
    EXPECT_EQ(got, bruteForce(cloud.boxes(), 0.05, &cell));
}

TEST(BroadPhaseVerlet, LargerMarginRebuildsLess) {
    const int n = 1000;
    std::vector<long> rebuilds;
    std::vector<double> meanCandidates;
    for (const Real margin : {0.02, 0.05, 0.1, 0.2}) {
        Cloud cloud(n, Matrix3r::Identity() * std::cbrt(1.5 * n), 1, 25); // same trajectory for all
        BroadPhase bp(BroadPhase::Params{margin});
        double sum = 0;
        const int steps = 200;
        for (int s = 0; s < steps; ++s) {
            cloud.step(0.005, 0.005);
            sum += bp.update(cloud.boxes()).size();
        }
        rebuilds.push_back(bp.stats().rebuilds);
        meanCandidates.push_back(sum / steps);
    }
    for (std::size_t k = 1; k < rebuilds.size(); ++k) {
        EXPECT_LT(rebuilds[k], rebuilds[k - 1]) << "margin index " << k;
        EXPECT_GT(meanCandidates[k], meanCandidates[k - 1]) << "margin index " << k;
    }
    EXPECT_LT(rebuilds.back(), 20);
    EXPECT_GT(rebuilds.front(), 50);
}
