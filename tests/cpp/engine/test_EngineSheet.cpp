// The engine's own membrane (engine/EngineSheet): an ElasticSheet met by particles through the
// facet contact rules, with no YADE body for any part of it.
#include "engine/PolyEllipsoidEngine.hpp"
#include "engine/SheetMeshes.hpp"
#include "support/Materials.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

using namespace pe;

namespace {
constexpr int kFirstId = 1000000;

// A flat square patch in z = 0, (n + 1)^2 nodes of spacing h, centred on the origin, wound +z; the
// border nodes fixed. Node (i, j) is i + (n + 1) j; the centre node is shared by six triangles.
std::shared_ptr<ElasticSheet> patch(int n, Real h) {
    std::vector<Vector3r> x;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            x.emplace_back((i - 0.5 * n) * h, (j - 0.5 * n) * h, 0);
    std::vector<std::array<int, 3>> t;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const int a = i + (n + 1) * j, b = a + 1, c = a + n + 1, d = c + 1;
            t.push_back({a, b, d});
            t.push_back({a, d, c});
        }
    auto s = std::make_shared<ElasticSheet>(x, t, std::vector<Real>(x.size(), 1e-4), 100.0, 1.0 / 3);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            if (i == 0 || j == 0 || i == n || j == n) s->setFixed(i + (n + 1) * j, true);
    return s;
}
} // namespace

TEST(EngineSheet, OneContactAtASharedVertexAndNodeForcesKeepResultantAndMoment) {
    const Real h = 1e-3, r = 0.6e-3, radius = 2e-5;
    auto sheet = patch(4, h);
    const int centre = 2 + 5 * 2;
    PolyEllipsoidEngine e;
    const int mat = e.addMaterial(test::pebbleMaterial());
    const int p = e.addPolyEllipsoid(0, PolyEllipsoid(r, r, r, r, r, r), mat, 1e-3);
    e.attachSheet(sheet, radius, mat, kFirstId, {});
    BodyState st;
    st.pos = Vector3r(0, 0, r + radius - 1e-5); // above the centre node, 10 um into the sheet
    e.setState(p, st);
    e.step(1e-6);
    // Six triangles share the vertex below the pebble; the mesh rule keeps one of their contacts.
    ASSERT_EQ(e.counters().contacts, 1);
    const Vector3r fp = e.force(p);
    ASSERT_GT(fp.z(), 0);
    Vector3r point = Vector3r::Zero();
    for (std::size_t i = 0; i < e.pairs().size(); ++i)
        if (e.pairs()[i].real) {
            point = e.contactOf(i).geom.contactPoint;
            EXPECT_GE(e.bodies().yadeId[e.pairs()[i].b1], kFirstId); // a sheet triangle's id
        }
    // The sheet's forces at its reference configuration are the contact's alone.
    Vector3r resultant = Vector3r::Zero(), moment = Vector3r::Zero();
    const std::vector<Vector3r>& x0 = sheet->referencePositions();
    for (int i = 0; i < sheet->numNodes(); ++i) {
        resultant += sheet->forces()[i];
        moment += x0[i].cross(sheet->forces()[i]);
    }
    const Real tol = 1e-12 * fp.norm();
    EXPECT_LT((resultant + fp).norm(), tol);
    EXPECT_LT((moment + point.cross(fp)).norm(), tol * r);
    EXPECT_LT((sheet->forces()[centre] + fp).norm(), tol); // at the vertex: all of it on that node
    // The sheet gives way under a pebble held in place.
    for (int k = 0; k < 200; ++k)
        e.step(1e-6);
    EXPECT_LT(sheet->positions()[centre].z(), -1e-7);
    // No force goes to a body the host would write back beyond the YADE bodies.
    EXPECT_EQ(e.yadeSlots(), 1);
    for (int s : e.loadedSlots())
        if (s >= e.yadeSlots()) {
            EXPECT_EQ(e.bodies().kind[s], BodyKind::Node);
        }
}

TEST(EngineSheet, PebbleInAPressurisedCylinderComesToRest) {
    // A closed-ended cylinder: the sheet's end rings clamped to two walls, inflated (an internal
    // pressure keeps a membrane without bending stiffness in tension, hence stable); a pebble held
    // pressing on its side from outside; the sheet comes to rest, pebble and pressure in balance
    // with the end reactions.
    const Real R = 5e-3, H = 8e-3, r = 1.5e-3, p = -200;
    const SheetMesh m = cylinderSheet(R, H, 16);
    auto sheet = std::make_shared<ElasticSheet>(m.nodes, m.triangles, std::vector<Real>(m.nodes.size(), 1e-5),
                                                100.0, 1.0 / 3);
    ASSERT_EQ(sheet->windingSense(Vector3r::Zero(), Vector3r::UnitZ()), 1);
    sheet->setPressure(p);
    sheet->setDamping(0.3);
    PolyEllipsoidEngine e;
    const int mat = e.addMaterial(test::pebbleMaterial());
    const int peb = e.addPolyEllipsoid(0, PolyEllipsoid(r, r, r, r, r, r), mat, 1e-3);
    const int bottom = e.addWall(1, 2, 1, mat), top = e.addWall(2, 2, -1, mat);
    std::vector<std::array<int, 2>> clamps;
    for (int i : m.ring(0))
        clamps.push_back({i, bottom});
    for (int i : m.ring(m.nRings - 1))
        clamps.push_back({i, top});
    e.attachSheet(sheet, 1e-5, mat, kFirstId, clamps);
    BodyState sp, sb, stop;
    sp.pos = Vector3r(R + r - 1e-4, 0, 0.5 * H); // 0.1 mm into the sheet at rest
    stop.pos = Vector3r(0, 0, H);
    e.setState(peb, sp);
    e.setState(bottom, sb);
    e.setState(top, stop);
    // The contact (kn = young r) with a node's mass limits the step, not the soft sheet.
    const Real dt =
        0.3 * std::min(sheet->criticalTimeStep(), std::sqrt(1e-5 / (test::pebbleMaterial().young * r)));
    Vector3r last = Vector3r::Zero();
    for (int k = 0; k < 40000; ++k) {
        e.step(dt);
        if (k == 38999) last = e.force(peb);
    }
    EXPECT_GE(e.counters().contacts, 1);
    const Vector3r f = e.force(peb);
    EXPECT_GT(f.x(), 0); // the sheet pushes the pebble outward
    EXPECT_LT((f - last).norm(), 1e-3 * f.norm());
    EXPECT_LT(sheet->kineticEnergy(), 1e-9 * sheet->elasticEnergy());
    // Static: on the free nodes the forces vanish; the clamped ones carry the rest, so pebble plus
    // ring reactions balance (the pressure has no resultant on the closed cylinder).
    Vector3r reactions = Vector3r::Zero();
    Real freeMax = 0;
    for (int i = 0; i < sheet->numNodes(); ++i)
        if (sheet->isFixed(i))
            reactions += sheet->forces()[i];
        else
            freeMax = std::max(freeMax, sheet->forces()[i].norm());
    EXPECT_LT(freeMax, 1e-3 * f.norm());
    EXPECT_LT((reactions.head<2>() + f.head<2>()).norm(), 1e-2 * f.norm());
    // Clamped rings stay with their walls.
    for (int i : m.ring(m.nRings - 1))
        EXPECT_NEAR(sheet->positions()[i].z(), H, 1e-15);
}

TEST(EngineSheet, ClampedRingFollowsItsWallAndBadInputIsRefused) {
    const SheetMesh m = cylinderSheet(5e-3, 8e-3, 12);
    auto sheet = std::make_shared<ElasticSheet>(m.nodes, m.triangles, std::vector<Real>(m.nodes.size(), 1e-5),
                                                100.0, 1.0 / 3);
    PolyEllipsoidEngine e;
    const int mat = e.addMaterial(test::pebbleMaterial());
    const int peb = e.addPolyEllipsoid(0, PolyEllipsoid(1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3), mat, 1e-3);
    const int top = e.addWall(5, 2, -1, mat);
    EXPECT_THROW(e.attachSheet(sheet, 1e-5, mat, 5, {}), std::invalid_argument); // not above id 5
    EXPECT_THROW(e.attachSheet(sheet, 1e-5, mat, kFirstId, {{0, peb}}), std::invalid_argument); // not a wall
    EXPECT_THROW(e.attachSheet(sheet, 1e-5, mat, kFirstId, {{-1, top}}), std::invalid_argument);
    EXPECT_EQ(e.bodies().size(), 2); // a refused sheet adds nothing
    std::vector<std::array<int, 2>> clamps;
    for (int i : m.ring(m.nRings - 1))
        clamps.push_back({i, top});
    e.attachSheet(sheet, 1e-5, mat, kFirstId, clamps);
    EXPECT_THROW(e.attachSheet(sheet, 1e-5, mat, kFirstId, clamps), std::invalid_argument);
    BodyState sw, sp;
    sw.pos = Vector3r(0, 0, 8e-3);
    sw.vel = Vector3r(0, 0, -0.1);
    sp.pos = Vector3r(0, 0, 4e-3);
    e.setState(top, sw);
    e.setState(peb, sp);
    for (int k = 0; k < 10; ++k)
        e.step(1e-5);
    for (int i : m.ring(m.nRings - 1))
        EXPECT_NEAR(sheet->positions()[i].z(), 8e-3 - 1e-5, 1e-15);
}
