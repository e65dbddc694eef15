// The reference's vertex filter keeps every vertex of the Minkowski difference: the hull of its
// candidates has the same vertices as the hull of all vertex differences, over every configuration
// class of the angular sweep, at the levels where the full hull is affordable in a test.
#include "verification/AngularScenarios.hpp"
#include "verification/MinkowskiVertexFilter.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace pe;
namespace as = pe::angular_scenario;

namespace {

using Key = std::array<Real, 3>;

std::set<Key> hullVertices(const std::vector<Vector3r>& w) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    std::vector<K::Point_3> pts;
    pts.reserve(w.size());
    for (const auto& p : w)
        pts.emplace_back(p.x(), p.y(), p.z());
    CGAL::Surface_mesh<K::Point_3> hull;
    CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
    std::set<Key> out;
    for (auto v : hull.vertices()) {
        const auto& p = hull.point(v);
        out.insert({p.x(), p.y(), p.z()});
    }
    return out;
}

// Returns the kept fraction of the differences.
double checkLevel(int level, int perClass) {
    std::mt19937_64 prng(70 + level);
    const as::Pool pool(prng, level, 8);
    std::size_t kept = 0, all = 0;
    for (int cls = 0; cls < as::NumClasses; ++cls) {
        std::mt19937_64 rng(7000 + 10 * level + cls);
        for (int i = 0; i < perClass; ++i) {
            const as::Config c = as::draw(cls, rng, pool);
            const auto A = as::worldVertices(*c.A, c.posA, c.oriA),
                       B = as::worldVertices(*c.B, c.posB, c.oriB);
            std::vector<Vector3r> every;
            for (const auto& a : A)
                for (const auto& b : B)
                    every.push_back(a - b);
            const auto some = reference::minkowskiVertexCandidates(A, B);
            EXPECT_EQ(hullVertices(every), hullVertices(some))
                << "level " << level << " class " << as::className(cls) << " configuration " << i;
            kept += some.size();
            all += every.size();
        }
    }
    return double(kept) / double(all);
}

} // namespace

TEST(MinkowskiVertexFilter, keepsEveryHullVertexAtLevels0To2) {
    for (int level = 0; level <= 2; ++level)
        checkLevel(level, 15);
}

TEST(MinkowskiVertexFilter, keepsEveryHullVertexAtLevel3AndDropsMostPoints) {
    const double kept = checkLevel(3, 3);
    std::printf("level 3: %.2f %% of the vertex differences kept\n", 100 * kept);
    EXPECT_LT(kept, 0.2);
}

TEST(MinkowskiVertexFilter, dropsPointsInsideThePolytope) {
    // A cube's centre and a face centre are no vertex of A - B: none of their differences is kept.
    std::vector<Vector3r> cube;
    for (int k = 0; k < 8; ++k)
        cube.emplace_back(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
    std::vector<Vector3r> A = cube;
    A.emplace_back(0, 0, 0);
    A.emplace_back(0, 0, 1);
    const auto w = reference::minkowskiVertexCandidates(A, cube);
    for (const auto& p : w)
        for (int k = 8; k < 10; ++k)
            for (const auto& b : cube)
                EXPECT_FALSE(p == A[k] - b);
    EXPECT_EQ(hullVertices(w).size(), 8u); // the hull of A - cube: a cube of side 4
}
