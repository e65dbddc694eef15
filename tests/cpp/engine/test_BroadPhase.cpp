// BroadPhase against brute force: every pair of overlapping boxes (with its cellDist in a periodic
// cell) found, nothing else, in open space and in orthogonal and sheared cells.
#include "engine/BroadPhase.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

using namespace pe;

namespace {

using Key = std::tuple<int, int, int, int, int>;

Key key(const CandidatePair& p) {
    return {p.id1, p.id2, p.cellDist[0], p.cellDist[1], p.cellDist[2]};
}

std::vector<Key> keys(const std::vector<CandidatePair>& pairs) {
    std::vector<Key> k;
    for (const auto& p : pairs)
        k.push_back(key(p));
    return k;
}

bool boxesOverlap(const Aabb& a, const Aabb& b, const Vector3r& shiftB) {
    for (int k = 0; k < 3; ++k)
        if (a.max[k] < b.min[k] + shiftB[k] || b.max[k] + shiftB[k] < a.min[k]) return false;
    return true;
}

Aabb inflate(const Aabb& b, Real m) {
    return {b.min.array() - m, b.max.array() + m};
}

// O(N^2) reference. In a cell, every shift within +-range of the difference of the bodies' own
// periods is tried, so a pair meeting two images would show up twice.
std::vector<Key> bruteForce(const std::vector<Aabb>& boxes, const std::vector<char>& active, Real margin,
                            const PeriodicCell* cell, int range = 1) {
    const int n = int(boxes.size());
    std::vector<Eigen::Vector3i> q(n, Eigen::Vector3i::Zero());
    if (cell)
        for (int i = 0; i < n; ++i)
            cell->wrapPt(0.5 * (boxes[i].min + boxes[i].max), q[i]);
    std::vector<Key> out;
    for (int i = 0; i < n; ++i) {
        if (!active.empty() && !active[i]) continue;
        const Aabb a = inflate(boxes[i], margin);
        for (int j = i + 1; j < n; ++j) {
            if (!active.empty() && !active[j]) continue;
            const Aabb b = inflate(boxes[j], margin);
            if (!cell) {
                if (boxesOverlap(a, b, Vector3r::Zero())) out.emplace_back(i, j, 0, 0, 0);
                continue;
            }
            for (int x = -range; x <= range; ++x)
                for (int y = -range; y <= range; ++y)
                    for (int z = -range; z <= range; ++z) {
                        const Eigen::Vector3i c = q[i] - q[j] + Eigen::Vector3i(x, y, z);
                        if (boxesOverlap(a, b, cell->intrShiftPos(c)))
                            out.emplace_back(i, j, c[0], c[1], c[2]);
                    }
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

void expectSortedUnique(const std::vector<CandidatePair>& pairs) {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        ASSERT_LT(pairs[k].id1, pairs[k].id2);
        if (k) {
            ASSERT_LT(std::make_pair(pairs[k - 1].id1, pairs[k - 1].id2),
                      std::make_pair(pairs[k].id1, pairs[k].id2));
        }
    }
}

Aabb boxAt(const Vector3r& c, const Vector3r& half) {
    return {c - half, c + half};
}

// Boxes of typical size ~d with random aspect, and a few large ones of 5 d and `largeSize`.
std::vector<Aabb> randomBoxesInCube(std::mt19937_64& rng, int n, Real side, Real d, Real largeSize) {
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Aabb> boxes;
    for (int i = 0; i < n; ++i) {
        const Vector3r c(side * u(rng), side * u(rng), side * u(rng));
        Vector3r half = 0.5 * d * Vector3r(0.5 + u(rng), 0.5 + u(rng), 0.5 + u(rng));
        if (i % 997 == 5) half *= 5;
        if (i % 1999 == 11) half = 0.5 * largeSize * Vector3r(0.6 + 0.4 * u(rng), 0.6 + 0.4 * u(rng), 1.0);
        boxes.push_back(boxAt(c, half));
    }
    return boxes;
}

Matrix3r shearedCell(Real L) {
    Matrix3r h;
    h << 1.0, 0.35, -0.2, //
        0.0, 0.9, 0.25,   //
        0.1, -0.15, 1.1;
    return L * h;
}

// Boxes anywhere in the cell, raw positions drifted by random whole periods (-3..3); a few are big
// but span less than `maxFrac` of the cell across each pair of faces (margin included).
std::vector<Aabb> randomBoxesInCell(std::mt19937_64& rng, const PeriodicCell& cell, int n, Real d,
                                    Real margin, Real maxFrac,
                                    std::vector<Eigen::Vector3i>* drift = nullptr) {
    std::uniform_real_distribution<double> u(0, 1);
    std::uniform_int_distribution<int> k(-3, 3);
    const Matrix3r absInv = cell.hSize.inverse().cwiseAbs();
    std::vector<Aabb> boxes;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3i shift(k(rng), k(rng), k(rng));
        if (drift) drift->push_back(shift);
        const Vector3r c = cell.hSize * (Vector3r(u(rng), u(rng), u(rng)) + shift.cast<Real>());
        Vector3r half = 0.5 * d * Vector3r(0.5 + u(rng), 0.5 + u(rng), 0.5 + u(rng));
        if (i % 211 == 3) {
            // Big: scale up until just below maxFrac of the cell.
            const Real frac = 2 * (absInv * (half.array() + margin).matrix()).maxCoeff();
            half *= (0.8 + 0.2 * u(rng)) * maxFrac / frac;
        }
        boxes.push_back(boxAt(c, half));
    }
    return boxes;
}

} // namespace

TEST(BroadPhase, OpenSpaceMatchesBruteForce) {
    std::mt19937_64 rng(1);
    const int n = 5000;
    const Real d = 1, margin = 0.05;
    const auto boxes = randomBoxesInCube(rng, n, std::cbrt(2.0 * n) * d, d, 40 * d);
    BroadPhase bp(BroadPhase::Params{margin});
    const auto& pairs = bp.update(boxes);
    EXPECT_TRUE(bp.rebuiltLastStep());
    expectSortedUnique(pairs);
    const auto ref = bruteForce(boxes, {}, margin, nullptr);
    EXPECT_GT(ref.size(), std::size_t(3 * n)); // a dense set: the test means something
    EXPECT_EQ(keys(pairs), ref);
    // Both paths ran: the 40 d boxes fill more grid cells than there are bodies; the others fill
    // their bounding box, so their grid is dense.
    EXPECT_EQ(bp.stats().largeBodies, 3);
    EXPECT_TRUE(bp.stats().denseGrid);
    EXPECT_EQ(bp.stats().candidatePairs, pairs.size());
}

TEST(BroadPhase, SameAnswerAtAnyScaleAndWithAFarOutlier) {
    std::mt19937_64 rng(2);
    const int n = 2000;
    auto boxes = randomBoxesInCube(rng, n, std::cbrt(2.0 * n), 1, 10);
    BroadPhase bp(BroadPhase::Params{0.02});
    const auto ref = keys(bp.update(boxes));
    for (Real s : {1e-3, 1e3}) {
        std::vector<Aabb> scaled;
        for (const auto& b : boxes)
            scaled.push_back({s * b.min, s * b.max});
        BroadPhase bs(BroadPhase::Params{0.02 * s});
        EXPECT_EQ(keys(bs.update(scaled)), ref) << "scale " << s;
    }
    // A body far away must not coarsen the hashed grid into something wrong.
    boxes.push_back(boxAt(Vector3r(1e7, -3e6, 5e5), Vector3r(0.5, 0.5, 0.5)));
    boxes.push_back(boxAt(Vector3r(1e7 + 0.9, -3e6, 5e5), Vector3r(0.5, 0.5, 0.5)));
    BroadPhase bo(BroadPhase::Params{0.02});
    auto expected = ref;
    expected.emplace_back(n, n + 1, 0, 0, 0);
    EXPECT_EQ(keys(bo.update(boxes)), expected);
    EXPECT_TRUE(bp.stats().denseGrid);
    EXPECT_FALSE(bo.stats().denseGrid) << "a dense grid out to the far bodies has far more cells than bodies";
}

TEST(BroadPhase, WideSizeDistributionCoarsensTheGrid) {
    // 11 % of the bodies 20 times the others: each fills a few hundred mean-sized cells, too few to
    // be "large" (N / 8 = 625) but too many together; the grid coarsens to keep entries within 32
    // per body.
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    const int n = 5000;
    auto boxes = randomBoxesInCube(rng, n, std::cbrt(8.0 * n), 1, 1);
    for (int i = 0; i < n; i += 9) {
        const Vector3r c = 0.5 * (boxes[i].min + boxes[i].max);
        boxes[i] = boxAt(c, Vector3r::Constant(10 * (0.8 + 0.2 * u(rng))));
    }
    BroadPhase bp(BroadPhase::Params{0.05});
    EXPECT_EQ(keys(bp.update(boxes)), bruteForce(boxes, {}, 0.05, nullptr));
    EXPECT_LE(bp.stats().gridEntries, std::size_t(32 * n + 1024));
    EXPECT_EQ(bp.stats().largeBodies, 0);
}

TEST(BroadPhase, ManyBigBodiesInACell) {
    // Every tenth body spans 0.45 of a sheared cell.
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(0, 1);
    const PeriodicCell cell(shearedCell(12));
    std::vector<Aabb> boxes = randomBoxesInCell(rng, cell, 1500, 0.5, 0.02, 0.45);
    const Matrix3r absInv = cell.hSize.inverse().cwiseAbs();
    for (std::size_t i = 0; i < boxes.size(); i += 10) {
        const Vector3r c = 0.5 * (boxes[i].min + boxes[i].max);
        const Vector3r half = Vector3r::Ones() * (0.45 / (2 * (absInv * Vector3r::Ones()).maxCoeff()) - 0.02);
        boxes[i] = boxAt(c, half * (0.8 + 0.2 * u(rng)));
    }
    BroadPhase bp(BroadPhase::Params{0.02});
    bp.setPeriodic(&cell);
    EXPECT_EQ(keys(bp.update(boxes)), bruteForce(boxes, {}, 0.02, &cell, 2));
    EXPECT_LE(bp.stats().gridEntries, std::size_t(32 * 1500 + 1024));
}

TEST(BroadPhase, InactiveBodiesTakeNoPart) {
    std::mt19937_64 rng(4);
    const int n = 3000;
    const auto boxes = randomBoxesInCube(rng, n, std::cbrt(2.0 * n), 1, 20);
    std::vector<char> active(n);
    std::bernoulli_distribution on(0.7);
    for (auto& a : active)
        a = on(rng);
    BroadPhase bp(BroadPhase::Params{0.1});
    EXPECT_EQ(keys(bp.update(boxes, active)), bruteForce(boxes, active, 0.1, nullptr));
    EXPECT_FALSE((bp.update(boxes, active), bp.rebuiltLastStep()));
    active[17] = !active[17];
    bp.update(boxes, active);
    EXPECT_TRUE(bp.rebuiltLastStep()) << "a changed mask must rebuild";
    EXPECT_EQ(keys(bp.pairs()), bruteForce(boxes, active, 0.1, nullptr));
}

TEST(BroadPhase, PassiveBodiesAreNeverPairedWithEachOther) {
    std::mt19937_64 rng(5);
    const int n = 2000;
    const auto boxes = randomBoxesInCube(rng, n, std::cbrt(2.0 * n), 1, 20);
    std::vector<char> active(n);
    std::discrete_distribution<int> kind({1, 3, 2}); // off, active, passive
    for (auto& a : active)
        a = char(kind(rng));
    std::vector<char> on(n);
    for (int i = 0; i < n; ++i)
        on[i] = active[i] != 0;
    std::vector<Key> expected;
    for (const Key& k : bruteForce(boxes, on, 0.1, nullptr))
        if (!(active[std::get<0>(k)] == 2 && active[std::get<1>(k)] == 2)) expected.push_back(k);
    BroadPhase bp(BroadPhase::Params{0.1});
    const auto got = keys(bp.update(boxes, active));
    ASSERT_LT(expected.size(), bruteForce(boxes, on, 0.1, nullptr).size()); // some were passive pairs
    EXPECT_EQ(got, expected);
    active[3] = active[3] == 2 ? 1 : 2;
    bp.update(boxes, active);
    EXPECT_TRUE(bp.rebuiltLastStep()) << "turning a body passive or active must rebuild";
}

TEST(BroadPhase, OrthogonalCellMatchesBruteForceWithCellDist) {
    std::mt19937_64 rng(5);
    const int n = 1500;
    const Real margin = 0.05;
    const PeriodicCell cell(Vector3r(12, 9, 15).asDiagonal());
    const auto boxes = randomBoxesInCell(rng, cell, n, 1, margin, 0.45);
    BroadPhase bp(BroadPhase::Params{margin});
    bp.setPeriodic(&cell);
    const auto& pairs = bp.update(boxes);
    expectSortedUnique(pairs);
    const auto ref = bruteForce(boxes, {}, margin, &cell, 2);
    EXPECT_GT(ref.size(), std::size_t(2 * n));
    EXPECT_EQ(keys(pairs), ref);
}

TEST(BroadPhase, ShearedCellMatchesBruteForceWithCellDist) {
    for (const int seed : {6, 7}) {
        std::mt19937_64 rng(seed);
        const int n = 1500;
        const Real margin = 0.03;
        const PeriodicCell cell(shearedCell(12));
        const auto boxes = randomBoxesInCell(rng, cell, n, 1, margin, 0.49);
        BroadPhase bp(BroadPhase::Params{margin});
        bp.setPeriodic(&cell);
        const auto& pairs = bp.update(boxes);
        expectSortedUnique(pairs);
        const auto ref = bruteForce(boxes, {}, margin, &cell, 2);
        EXPECT_GT(ref.size(), std::size_t(2 * n));
        EXPECT_EQ(keys(pairs), ref) << "seed " << seed;
        // The engine's use: body 2 at pos2 + hSize cellDist really meets body 1.
        for (const auto& p : pairs)
            ASSERT_TRUE(boxesOverlap(inflate(boxes[p.id1], margin), inflate(boxes[p.id2], margin),
                                     cell.intrShiftPos(p.cellDist)));
    }
}

TEST(BroadPhase, SmallCellWithBodiesNearlyHalfItsSize) {
    // A handful of bodies, each almost half the cell, every one crossing faces: every pair through
    // exactly its one image.
    std::mt19937_64 rng(8);
    const PeriodicCell cell(shearedCell(1));
    for (int rep = 0; rep < 50; ++rep) {
        const auto boxes = randomBoxesInCell(rng, cell, 12, 0.4, 0, 0.49);
        std::vector<Aabb> big;
        const Matrix3r absInv = cell.hSize.inverse().cwiseAbs();
        for (const auto& b : boxes) {
            const Vector3r c = 0.5 * (b.min + b.max), half = 0.5 * (b.max - b.min);
            const Real frac = 2 * (absInv * half).maxCoeff();
            big.push_back(boxAt(c, half * 0.49 / frac));
        }
        BroadPhase bp;
        bp.setPeriodic(&cell);
        ASSERT_EQ(keys(bp.update(big)), bruteForce(big, {}, 0, &cell, 2)) << "rep " << rep;
    }
}

TEST(BroadPhase, SparseCellWithBodiesOfNearlyHalfTheCell) {
    // A sparse cell (the grid is capped by the body count, so coarse) with a few bodies of almost
    // half the cell among small ones.
    const PeriodicCell cell(shearedCell(12));
    const Matrix3r absInv = cell.hSize.inverse().cwiseAbs();
    std::uniform_real_distribution<double> u(0, 1);
    for (const int seed : {11, 12, 13, 14, 15}) {
        std::mt19937_64 rng(seed);
        auto boxes = randomBoxesInCell(rng, cell, 60, 0.5, 0.02, 0.49);
        for (int k = 0; k < 4; ++k) {
            const Vector3r c = cell.hSize * Vector3r(u(rng), u(rng), u(rng));
            const Vector3r half(0.5 + u(rng), 0.5 + u(rng), 0.5 + u(rng));
            const Real frac = 2 * (absInv * (half.array() + 0.02).matrix()).maxCoeff();
            boxes.push_back(boxAt(c, half * (0.8 + 0.19 * u(rng)) * 0.49 / frac));
        }
        BroadPhase bp(BroadPhase::Params{0.02});
        bp.setPeriodic(&cell);
        EXPECT_EQ(keys(bp.update(boxes)), bruteForce(boxes, {}, 0.02, &cell, 2)) << "seed " << seed;
    }
}

TEST(BroadPhase, DriftByWholePeriodsShiftsCellDist) {
    // Moving body i by hSize k_i changes nothing physical: cellDist' = cellDist + k_1 - k_2.
    std::mt19937_64 rng(9);
    const PeriodicCell cell(shearedCell(10));
    std::vector<Eigen::Vector3i> drift;
    const auto boxes = randomBoxesInCell(rng, cell, 1000, 1, 0.02, 0.45, &drift);
    std::vector<Aabb> wrapped;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        const Vector3r s = cell.intrShiftPos(drift[i]);
        wrapped.push_back({boxes[i].min - s, boxes[i].max - s});
    }
    BroadPhase a(BroadPhase::Params{0.02}), b(BroadPhase::Params{0.02});
    a.setPeriodic(&cell);
    b.setPeriodic(&cell);
    const auto& pa = a.update(boxes);
    const auto& pb = b.update(wrapped);
    ASSERT_EQ(pa.size(), pb.size());
    ASSERT_GT(pa.size(), 1000u);
    for (std::size_t k = 0; k < pa.size(); ++k) {
        ASSERT_EQ(pa[k].id1, pb[k].id1);
        ASSERT_EQ(pa[k].id2, pb[k].id2);
        ASSERT_EQ(pa[k].cellDist, pb[k].cellDist + drift[pa[k].id1] - drift[pa[k].id2]);
    }
}

TEST(BroadPhase, DeterministicOutput) {
    std::mt19937_64 rng(10);
    const PeriodicCell cell(shearedCell(12));
    const auto boxes = randomBoxesInCell(rng, cell, 1500, 1, 0.05, 0.45);
    BroadPhase a(BroadPhase::Params{0.05}), b(BroadPhase::Params{0.05});
    a.setPeriodic(&cell);
    b.setPeriodic(&cell);
    const auto pa = a.update(boxes);
    b.update(randomBoxesInCell(rng, cell, 700, 1, 0.05, 0.45)); // a different history
    EXPECT_TRUE(b.update(boxes) == pa);
}

TEST(BroadPhase, RejectsBadInput) {
    EXPECT_THROW(BroadPhase(BroadPhase::Params{-0.1}), std::invalid_argument);
    EXPECT_THROW(BroadPhase(BroadPhase::Params{std::nan("")}), std::invalid_argument);
    std::vector<Aabb> boxes{boxAt(Vector3r::Zero(), Vector3r::Ones()),
                            boxAt(Vector3r::Ones(), Vector3r::Ones())};
    BroadPhase bp;
    EXPECT_THROW(bp.update(boxes, std::vector<char>(3, 1)), std::invalid_argument);
    boxes[1].min[2] = std::nan("");
    try {
        bp.update(boxes);
        FAIL() << "NaN box accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("body 1"), std::string::npos) << e.what();
    }
    std::swap(boxes[1].min, boxes[1].max);
    EXPECT_THROW(bp.update(boxes), std::invalid_argument);
}

TEST(BroadPhase, RefusesBoxesOfHalfTheCell) {
    const PeriodicCell cell(Vector3r(4, 4, 4).asDiagonal());
    BroadPhase bp(BroadPhase::Params{0.1});
    bp.setPeriodic(&cell);
    // 1.9 + 2 * 0.1 margin = 2.1 > half of 4 along y.
    const std::vector<Aabb> boxes{boxAt(Vector3r(1, 1, 1), Vector3r(0.5, 0.95, 0.5)),
                                  boxAt(Vector3r(3, 3, 3), Vector3r(0.5, 0.5, 0.5))};
    try {
        bp.update(boxes);
        FAIL() << "box wider than half the cell accepted";
    } catch (const std::invalid_argument& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("body 0"), std::string::npos) << m;
        EXPECT_NE(m.find("spans 0.525"), std::string::npos) << m;
        EXPECT_NE(m.find("base vector 1"), std::string::npos) << m;
        EXPECT_NE(m.find("cell width 4"), std::string::npos) << m;
    }
    // Just below the limit is accepted, and the two bodies meet through the image that touches.
    BroadPhase ok(BroadPhase::Params{0.1});
    ok.setPeriodic(&cell);
    const std::vector<Aabb> fine{boxAt(Vector3r(0.2, 1, 1), Vector3r(0.5, 0.85, 0.5)),
                                 boxAt(Vector3r(3.5, 1.2, 1.1), Vector3r(0.5, 0.5, 0.5))};
    const auto& pairs = ok.update(fine);
    ASSERT_EQ(pairs.size(), 1u);
    EXPECT_EQ(pairs[0].cellDist, Eigen::Vector3i(-1, 0, 0));
}
