#include "engine/Membrane.hpp"
#include "engine/PolyEllipsoidEngine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace pe;

namespace {
const std::array<Vector3r, 3> tri{Vector3r(0, 0, 0), Vector3r(2, 0, 0), Vector3r(0, 1, 0.5)};

Vector3r moment(const std::array<Vector3r, 3>& v, const NodeLoads& l, const Vector3r& about) {
    Vector3r m = Vector3r::Zero();
    for (int k = 0; k < 3; ++k)
        m += (v[k] - about).cross(l.force[k]) + l.torque[k];
    return m;
}
} // namespace

TEST(Membrane, WeightsAreBarycentricInsideAndClampedOutside) {
    const Vector3r w0(0.2, 0.5, 0.3);
    const Vector3r p = w0[0] * tri[0] + w0[1] * tri[1] + w0[2] * tri[2];
    const Vector3r n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalized();
    // Off the plane along the normal (a PFacet's radius): same weights.
    EXPECT_LT((triangleWeights(p + 0.3 * n, tri) - w0).norm(), 1e-14);
    // Beyond edge v0-v1: on that edge.
    const Vector3r w = triangleWeights(Vector3r(1, -3, 0), tri);
    EXPECT_NEAR(w.sum(), 1, 1e-15);
    EXPECT_EQ(w[2], 0);
    EXPECT_NEAR(w[1], 0.5, 1e-14);
    // Beyond a vertex: that vertex alone.
    EXPECT_LT((triangleWeights(Vector3r(5, -1, 0), tri) - Vector3r(0, 1, 0)).norm(), 1e-15);
}

TEST(Membrane, SplitKeepsResultantAndMomentAboutAnyPoint) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-2, 2);
    for (int k = 0; k < 200; ++k) {
        const Vector3r p(u(rng), u(rng), u(rng)), F(u(rng), u(rng), u(rng)), about(u(rng), u(rng), u(rng));
        const NodeLoads l = splitOnNodes(tri, p, F);
        EXPECT_LT((l.force[0] + l.force[1] + l.force[2] - F).norm(), 1e-14 * F.norm());
        EXPECT_LT((moment(tri, l, about) - (p - about).cross(F)).norm(), 1e-13 * (1 + F.norm() * 10));
        for (int j = 0; j < 3; ++j)
            EXPECT_GE(l.force[j].dot(F), -1e-15); // no node pulled against F
    }
}

TEST(Membrane, OutwardSenseFollowsTheAxis) {
    // A facet at x = 1 facing +x (winding) is outward for an axis along z through the origin.
    const std::array<Vector3r, 3> v{Vector3r(1, -1, 0), Vector3r(1, 1, 0), Vector3r(1, 0, 1)};
    ASSERT_GT(areaVector(v).x(), 0);
    EXPECT_EQ(outwardSense(v, Vector3r::Zero(), Vector3r::UnitZ()), 1);
    EXPECT_EQ(outwardSense(v, Vector3r(2, 0, 0), Vector3r::UnitZ()), -1);
    // Seen edge-on from the axis: undecided.
    EXPECT_EQ(outwardSense(v, Vector3r(1, -5, 0), Vector3r::UnitZ()), 0);
}

namespace {
// A closed prism of PFacets around the z axis (n sides, two node rings at z = 0 and h).
struct Prism {
    PolyEllipsoidEngine e;
    std::vector<int> nodes, facets;
    int mat;
    Prism(int n, Real R, Real h, Real radius) {
        FrictMat m;
        m.young = 1e7;
        m.poisson = 0.3;
        m.frictionAngle = 0.4;
        mat = e.addMaterial(m);
        for (int ring = 0; ring < 2; ++ring)
            for (int k = 0; k < n; ++k) {
                const int s = e.addNode(100 + ring * n + k, 1.0);
                BodyState st;
                const Real a = 2 * M_PI * k / n;
                st.pos = Vector3r(R * std::cos(a), R * std::sin(a), ring * h);
                e.setState(s, st);
                nodes.push_back(s);
            }
        for (int k = 0; k < n; ++k) {
            const int a = nodes[k], b = nodes[(k + 1) % n], c = nodes[n + k], d = nodes[n + (k + 1) % n];
            // alternate winding on purpose: the sense comes from the axis, not from the order
            facets.push_back(e.addPFacet(200 + 2 * k, {a, b, d}, radius, mat));
            facets.push_back(e.addPFacet(201 + 2 * k, {a, c, d}, radius, mat));
            e.setState(facets.back() - 1, BodyState());
            e.setState(facets.back(), BodyState());
        }
    }
};
} // namespace

TEST(Membrane, PressureOnAClosedPrismPushesEveryNodeInwardWithZeroResultant) {
    const int n = 12;
    const Real R = 1, h = 0.5, p = 1e3;
    Prism pr(n, R, h, 0.01);
    pr.e.setMembranePressure(pr.facets, p, Vector3r::Zero(), Vector3r::UnitZ());
    pr.e.step(1e-4);
    Vector3r total = Vector3r::Zero();
    Real radialSum = 0;
    for (int s : pr.nodes) {
        const Vector3r f = pr.e.force(s);
        const Vector3r r = pr.e.bodies().state[s].pos;
        total += f;
        const Vector3r radial = Vector3r(r.x(), r.y(), 0).normalized();
        EXPECT_LT(f.dot(radial), 0) << s;
        radialSum -= f.dot(radial);
    }
    EXPECT_LT(total.norm(), 1e-12 * p);
    // p times the lateral area, projected radially: sum over sides of p * (side * h) * cos(pi / n).
    const Real side = 2 * R * std::sin(M_PI / n);
    EXPECT_NEAR(radialSum, p * n * side * h * std::cos(M_PI / n), 1e-9 * p);
}

TEST(Membrane, ParticleOnAPFacetLoadsItsNodesWithTheReaction) {
    Prism pr(6, 2.0, 1.0, 0.05);
    // A particle pressed against the inside of the facet between nodes 0, 1 and their upper pair.
    const PolyEllipsoid shape(0.3, 0.25, 0.2, 0.2, 0.25, 0.15);
    const int s = pr.e.addPolyEllipsoid(1, shape, pr.mat, 1.0);
    // The hexagon's face between nodes 0 and 1 faces the direction at 30 degrees, at sqrt(3) from the
    // axis; its inner surface is the PFacet radius nearer. The particle reaches about 0.29 that way.
    BodyState st;
    const Vector3r dir(std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
    st.pos = (std::sqrt(3.0) - 0.05 - 0.25) * dir + Vector3r(0, 0, 0.5);
    pr.e.setState(s, st);
    pr.e.step(1e-4);
    ASSERT_GE(pr.e.counters().contacts, 1);
    Vector3r onNodes = Vector3r::Zero(), momentNodes = Vector3r::Zero();
    for (int nd : pr.nodes) {
        onNodes += pr.e.force(nd);
        momentNodes += pr.e.bodies().state[nd].pos.cross(pr.e.force(nd)) + pr.e.torque(nd);
    }
    const Vector3r fp = pr.e.force(s);
    ASSERT_GT(fp.norm(), 0);
    // The particle is pushed inward; the nodes take exactly the opposite force and moment.
    EXPECT_LT(fp.dot(Vector3r(st.pos.x(), st.pos.y(), 0)), 0);
    EXPECT_LT((onNodes + fp).norm(), 1e-12 * fp.norm());
    const Vector3r momentParticle = st.pos.cross(fp) + pr.e.torque(s);
    EXPECT_LT((momentNodes + momentParticle).norm(), 1e-11 * fp.norm());
    // No facet body gets a force of its own: it is massless, its nodes carry it.
    for (int f : pr.facets)
        EXPECT_EQ(pr.e.force(f), Vector3r::Zero());
}

TEST(Membrane, BadInputIsRefusedWithTheValue) {
    Prism pr(4, 1, 1, 0.01);
    EXPECT_THROW(pr.e.addNode(999, -1.0), std::invalid_argument);
    EXPECT_THROW(pr.e.addPFacet(999, {pr.nodes[0], pr.nodes[0], pr.nodes[1]}, 0.01, pr.mat),
                 std::invalid_argument);
    EXPECT_THROW(pr.e.addPFacet(999, {pr.nodes[0], pr.nodes[1], pr.facets[0]}, 0.01, pr.mat),
                 std::invalid_argument);
    EXPECT_THROW(pr.e.addPFacet(999, {pr.nodes[0], pr.nodes[1], pr.nodes[2]}, -1, pr.mat),
                 std::invalid_argument);
    EXPECT_THROW(pr.e.setMembranePressure({pr.nodes[0]}, 1, Vector3r::Zero(), Vector3r::UnitZ()),
                 std::invalid_argument);
    EXPECT_THROW(pr.e.setMembranePressure(pr.facets, NAN, Vector3r::Zero(), Vector3r::UnitZ()),
                 std::invalid_argument);
    EXPECT_THROW(pr.e.setMembranePressure(pr.facets, 1, Vector3r::Zero(), Vector3r::Zero()),
                 std::invalid_argument);
}
