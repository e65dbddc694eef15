#include "shape/OctahedronMesh.hpp"
#include "support/ExactConvexity.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <set>
#include <thread>

using namespace pe;

namespace {
using Key = std::array<double, 3>;
Key key(const Vector3r& u) {
    return {u[0], u[1], u[2]};
}
} // namespace

TEST(OctahedronMesh, CountsPerLevel) {
    const int vertices[] = {6, 18, 66, 258, 1026};
    for (int L = 0; L <= OctahedronMesh::maxLevel; ++L) {
        const OctahedronMesh& m = OctahedronMesh::ofLevel(L);
        const int p = 1 << (2 * L); // 4^L
        EXPECT_EQ(m.level(), L);
        EXPECT_EQ(m.vertexCount(), vertices[L]);
        EXPECT_EQ(m.faceCount(), 8 * p);
        EXPECT_EQ(m.edgeCount(), 12 * p);
        EXPECT_EQ(m.vertexCount() - m.edgeCount() + m.faceCount(), 2) << "level " << L;
    }
}

TEST(OctahedronMesh, RefusesLevelOutOfRange) {
    for (int L : {-1, 5, 100}) {
        try {
            OctahedronMesh::ofLevel(L);
            FAIL() << L;
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("level = " + std::to_string(L)), std::string::npos)
                << e.what();
        }
    }
}

TEST(OctahedronMesh, ClosedOrientedManifoldWithMatchingAdjacency) {
    for (int L = 0; L <= OctahedronMesh::maxLevel; ++L) {
        const OctahedronMesh& m = OctahedronMesh::ofLevel(L);
        std::map<std::pair<int, int>, int> directed;
        for (const auto& f : m.faces())
            for (int e = 0; e < 3; ++e)
                ++directed[{f[e], f[(e + 1) % 3]}];
        std::set<std::pair<int, int>> fromFaces;
        for (const auto& [edge, n] : directed) {
            EXPECT_EQ(n, 1) << "level " << L << ": edge run twice the same way";
            EXPECT_EQ(directed.count({edge.second, edge.first}), 1u) << "level " << L << ": boundary edge";
            fromFaces.insert(edge);
        }
        std::set<std::pair<int, int>> fromAdjacency;
        for (int i = 0; i < m.vertexCount(); ++i)
            for (int k = 0; k < m.neighbourCount(i); ++k)
                EXPECT_TRUE(fromAdjacency.insert({i, m.neighbours(i)[k]}).second) << "duplicate neighbour";
        EXPECT_EQ(fromAdjacency, fromFaces) << "level " << L;
    }
}

TEST(OctahedronMesh, UnitDirectionsFacesInOneOctantOutward) {
    for (int L = 0; L <= OctahedronMesh::maxLevel; ++L) {
        const OctahedronMesh& m = OctahedronMesh::ofLevel(L);
        const auto& u = m.directions();
        for (int k = 0; k < 6; ++k)
            EXPECT_EQ(u[k], (k % 2 ? -1.0 : 1.0) * Vector3r::Unit(k / 2));
        for (const auto& d : u) {
            EXPECT_NEAR(d.norm(), 1, 2e-16);
            // On a principal plane a coordinate is exactly zero, not a rounding residue.
            for (int k = 0; k < 3; ++k)
                if (std::abs(d[k]) < 1e-3) {
                    EXPECT_EQ(d[k], 0) << "level " << L;
                }
        }
        for (const auto& f : m.faces()) {
            const Vector3r c = u[f[0]] + u[f[1]] + u[f[2]];
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k) {
                    ASSERT_NE(c[k], 0);
                    EXPECT_GE(u[f[j]][k] * c[k], 0) << "level " << L << ": face straddles a principal plane";
                }
            EXPECT_GT((u[f[1]] - u[f[0]]).cross(u[f[2]] - u[f[0]]).dot(c), 0) << "level " << L;
        }
    }
}

TEST(OctahedronMesh, MirrorSymmetricBitForBit) {
    for (int L = 0; L <= OctahedronMesh::maxLevel; ++L) {
        const OctahedronMesh& m = OctahedronMesh::ofLevel(L);
        std::map<Key, int> index;
        for (int i = 0; i < m.vertexCount(); ++i)
            index[key(m.directions()[i])] = i;
        ASSERT_EQ(int(index.size()), m.vertexCount());
        std::set<std::array<int, 3>> faces;
        for (const auto& f : m.faces())
            faces.insert({f[0], f[1], f[2]});
        for (int axis = 0; axis < 3; ++axis) {
            std::vector<int> image(m.vertexCount());
            for (int i = 0; i < m.vertexCount(); ++i) {
                Vector3r r = m.directions()[i];
                r[axis] = -r[axis];
                const auto it = index.find(key(r));
                ASSERT_NE(it, index.end())
                    << "level " << L << " axis " << axis << ": no mirror of vertex " << i;
                image[i] = it->second;
            }
            // A reflection reverses the winding: (a, b, c) becomes (a', c', b'), up to rotation.
            for (const auto& f : m.faces()) {
                const int a = image[f[0]], b = image[f[2]], c = image[f[1]];
                EXPECT_TRUE(faces.count({a, b, c}) + faces.count({b, c, a}) + faces.count({c, a, b}) == 1)
                    << "level " << L << " axis " << axis;
            }
        }
    }
}

TEST(OctahedronMesh, PolyhedronOfDirectionsIsStrictlyConvex) {
    for (int L = 0; L <= OctahedronMesh::maxLevel; ++L) {
        const OctahedronMesh& m = OctahedronMesh::ofLevel(L);
        EXPECT_EQ(test::nonConvexEdges(m.directions(), test::edgeQuads(m.faces())), 0) << "level " << L;
        test::ExactSurface s(m.vertexCount(), m.faces());
        s.setPoints(m.directions());
        EXPECT_TRUE(s.isStronglyConvex()) << "level " << L;
    }
}

TEST(OctahedronMesh, NearestAxisVertex) {
    const auto& u = OctahedronMesh::ofLevel(0).directions();
    for (const Vector3r& n :
         {Vector3r(1, .5, -.9), Vector3r(-.1, -2, 1.9), Vector3r(0, 0, -1), Vector3r(-3, 1, 1)}) {
        const int k = OctahedronMesh::nearestAxisVertex(n);
        for (int j = 0; j < 6; ++j)
            EXPECT_GE(n.dot(u[k]), n.dot(u[j])) << n.transpose();
    }
}

TEST(OctahedronMesh, SameTablesFromConcurrentFirstUse) {
    // Run first in a fresh process this races the lazy build; every thread must see one table.
    std::array<const OctahedronMesh*, 4> seen{};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&seen, t] { seen[t] = &OctahedronMesh::ofLevel(3); });
    for (auto& t : threads)
        t.join();
    for (int t = 1; t < 4; ++t)
        EXPECT_EQ(seen[t], seen[0]);
    EXPECT_EQ(seen[0]->vertexCount(), 258);
}
