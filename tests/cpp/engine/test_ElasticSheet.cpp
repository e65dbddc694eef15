#include "engine/ElasticSheet.hpp"
#include "engine/SheetMeshes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

using namespace pe;

namespace {

// The demo's membrane (scripts/triaxialMembrane.py, 300 pebbles): sample radius ~0.011 m, height
// ~0.043 m, thickness 0.1 dMin = 3e-4 m, 22 nodes per ring, a smallest pebble's node mass, and the
// script's membraneStiffness.
constexpr Real demoRadius = 0.011 + 0.5 * 3e-4; // node centres [m]
constexpr Real demoHeight = 0.043;              // [m]
constexpr int demoCirc = 22;
constexpr Real demoNodeMass = 2650 * M_PI / 6 * 3e-3 * 3e-3 * 3e-3; // [kg]
constexpr Real demoEt = 100;                                        // [N/m]

ElasticSheet sheetOf(const SheetMesh& m, Real et, Real nu, Real mass) {
    return ElasticSheet(m.nodes, m.triangles, std::vector<Real>(m.nodes.size(), mass), et, nu);
}

// A rectangular patch [0, lx] x [0, ly] of nx x ny nodes, interior nodes jittered (so the triangles
// are irregular), diagonals alternating, wound +z; then placed by the rotation q.
struct Patch {
    SheetMesh mesh;
    std::vector<Vector3r> local; // reference coordinates in the patch's own plane
    Real lx, ly;
    int nx, ny;
    int id(int i, int j) const { return j * nx + i; }
};

Patch patch(int nx, int ny, Real lx, Real ly, Real jitter, const Matrix3r& q, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    Patch p;
    p.lx = lx, p.ly = ly, p.nx = nx, p.ny = ny;
    const Real hx = lx / (nx - 1), hy = ly / (ny - 1);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            Vector3r X(i * hx, j * hy, 0);
            if (i > 0 && i < nx - 1) X.x() += jitter * hx * u(rng);
            if (j > 0 && j < ny - 1) X.y() += jitter * hy * u(rng);
            p.local.push_back(X);
            p.mesh.nodes.push_back(q * X);
        }
    for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
            const int a = p.id(i, j), b = p.id(i + 1, j), c = p.id(i + 1, j + 1), d = p.id(i, j + 1);
            if ((i + j) % 2 == 0) {
                p.mesh.triangles.push_back({a, b, c});
                p.mesh.triangles.push_back({a, c, d});
            } else {
                p.mesh.triangles.push_back({a, b, d});
                p.mesh.triangles.push_back({b, c, d});
            }
        }
    return p;
}

Matrix3r rotation(Real angle, const Vector3r& axis) {
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// What a uniaxial stretch lam of the patch (x, in its plane) with lateral stretch mu shows in the
// patch's own frame.
struct StretchForces {
    Real right = 0;    // x reaction the right edge needs: minus the sum of the sheet's x forces on it [N]
    Real left = 0;     // ... the left edge
    Real top = 0;      // sum of the y forces on the top edge
    Real interior = 0; // largest force on a node inside
    Real lateral = 0;  // largest |y force| on any node
};

StretchForces stretch(ElasticSheet& s, const Patch& p, const Matrix3r& q, Real lam, Real mu) {
    for (int i = 0; i < s.numNodes(); ++i)
        s.setPosition(i, q * Vector3r(lam * p.local[i].x(), mu * p.local[i].y(), 0));
    s.computeForces();
    StretchForces out;
    for (int j = 0; j < p.ny; ++j)
        for (int i = 0; i < p.nx; ++i) {
            const Vector3r f = q.transpose() * s.forces()[p.id(i, j)];
            if (i == p.nx - 1) out.right -= f.x();
            if (i == 0) out.left -= f.x();
            if (j == p.ny - 1) out.top += f.y();
            if (i > 0 && i < p.nx - 1 && j > 0 && j < p.ny - 1)
                out.interior = std::max(out.interior, f.norm());
            out.lateral = std::max(out.lateral, std::abs(f.y()));
        }
    return out;
}

// The lateral stretch at which the top edge is free (no y force), by secant iteration.
Real freeLateralStretch(ElasticSheet& s, const Patch& p, const Matrix3r& q, Real lam) {
    Real m0 = 1, m1 = 1 - s.poisson() * (lam - 1);
    Real g0 = stretch(s, p, q, lam, m0).top, g1 = stretch(s, p, q, lam, m1).top;
    for (int it = 0; it < 60 && g1 != g0 && m1 != m0; ++it) {
        const Real m2 = m1 - g1 * (m1 - m0) / (g1 - g0);
        m0 = m1, g0 = g1;
        m1 = m2, g1 = stretch(s, p, q, lam, m1).top;
    }
    return m1;
}

// A closed membrane: the demo cylinder with two fan caps (a centre node each), wound outward.
SheetMesh closedCylinder(Real r, Real h, int nCirc) {
    SheetMesh m = cylinderSheet(r, h, nCirc);
    const int bottom = int(m.nodes.size()), top = bottom + 1;
    m.nodes.push_back(Vector3r(0, 0, 0));
    m.nodes.push_back(Vector3r(0, 0, h));
    const std::vector<int> lo = m.ring(0), hi = m.ring(m.nRings - 1);
    for (int i = 0; i < nCirc; ++i) {
        const int i1 = (i + 1) % nCirc;
        m.triangles.push_back({bottom, lo[i1], lo[i]});
        m.triangles.push_back({top, hi[i], hi[i1]});
    }
    return m;
}

void expectThrowNaming(const std::function<void()>& f, const std::string& name) {
    try {
        f();
        ADD_FAILURE() << "no exception; expected one naming '" << name << "'";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(name), std::string::npos)
            << e.what() << " does not name " << name;
    }
}

} // namespace

// 1. Flat patch, uniaxial stretch along x with the lateral edges free: the reaction over the strain
// gives Et and the free lateral contraction gives nu in the small-strain limit (central differences
// at strains 1e-4 and 2e-4, Richardson-extrapolated: truncation O(strain^4), rounding ~1e-12), and
// at large stretch the St Venant-Kirchhoff values: nominal stress Et lam (lam^2 - 1) / 2, lateral
// stretch sqrt(1 - nu (lam^2 - 1)). The patch is irregular and lies in a tilted plane.
TEST(ElasticSheet, FlatPatchUniaxialStretchGivesEtAndPoisson) {
    std::mt19937_64 rng(3);
    const Real et = 400, nu = 0.3, lx = 0.03, ly = 0.02;
    const Matrix3r q = rotation(0.7, Vector3r(1, 2, 3));
    const Patch p = patch(6, 5, lx, ly, 0.3, q, rng);
    ElasticSheet s = sheetOf(p.mesh, et, nu, 1e-4);

    // Central differences at strain eps: (d reaction / d strain) / ly and -(d mu / d lam).
    auto slopes = [&](Real eps) {
        const Real muPlus = freeLateralStretch(s, p, q, 1 + eps),
                   muMinus = freeLateralStretch(s, p, q, 1 - eps);
        const StretchForces plus = stretch(s, p, q, 1 + eps, muPlus),
                            minus = stretch(s, p, q, 1 - eps, muMinus);
        // Equilibrium: the left edge balances the right, no node inside is loaded.
        EXPECT_LT(std::abs(plus.left + plus.right), 1e-10 * plus.right);
        EXPECT_LT(plus.interior, 1e-10 * plus.right);
        return std::make_pair((plus.right - minus.right) / (2 * eps * ly), -(muPlus - muMinus) / (2 * eps));
    };
    const auto h = slopes(1e-4), h2 = slopes(2e-4);
    const Real etMeasured = (4 * h.first - h2.first) / 3, nuMeasured = (4 * h.second - h2.second) / 3;
    std::printf("[ measured ] small strain: Et %.12g (rel. err %.2e), nu %.12g (rel. err %.2e)\n", etMeasured,
                etMeasured / et - 1, nuMeasured, nuMeasured / nu - 1);
    EXPECT_LT(std::abs(etMeasured / et - 1), 1e-10);
    EXPECT_LT(std::abs(nuMeasured / nu - 1), 1e-10);

    for (const Real lam : {1.2, 0.95, 1.5}) {
        const Real mu = freeLateralStretch(s, p, q, lam);
        const StretchForces f = stretch(s, p, q, lam, mu);
        const Real sxx = et * 0.5 * (lam * lam - 1); // S_11 with S_22 = 0
        const Real nominal = lam * sxx * ly;
        const Real muExpected = std::sqrt(1 - nu * (lam * lam - 1));
        std::printf("[ measured ] lam %.2f: reaction rel. err %.2e, lateral stretch rel. err %.2e\n", lam,
                    f.right / nominal - 1, mu / muExpected - 1);
        EXPECT_LT(std::abs(f.right / nominal - 1), 1e-10) << lam;
        EXPECT_LT(std::abs(mu / muExpected - 1), 1e-10) << lam;
        EXPECT_LT(f.interior, 1e-10 * std::abs(nominal)) << lam;
        EXPECT_LT(f.lateral, 1e-10 * std::abs(nominal)) << lam;
        // The Cauchy resultant of every element: n_11 = lam S_11 / mu, nothing else.
        for (int t = 0; t < s.numTriangles(); ++t) {
            const Matrix3r n = q.transpose() * s.elementStress(t) * q;
            EXPECT_NEAR(n(0, 0), lam * sxx / mu, 1e-10 * std::abs(sxx)) << lam << " " << t;
            EXPECT_LT((n - Vector3r(n(0, 0), 0, 0).asDiagonal().toDenseMatrix()).norm(),
                      1e-10 * std::abs(sxx));
        }
    }
}

// 2. Rigid rotations (up to pi) and translations of an unstressed sheet: zero force to rounding (a
// small-strain element would carry Et side (1 - cos angle)); and a deformed sheet's forces rotate
// with it, with no resultant and no moment.
TEST(ElasticSheet, RigidMotionCarriesNoForceAndForcesAreObjective) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    const SheetMesh m = cylinderSheet(demoRadius, demoHeight, demoCirc);
    ElasticSheet s = sheetOf(m, demoEt, 0.3, demoNodeMass);
    const Real side = 2 * demoRadius * std::sin(M_PI / demoCirc);
    const Real scale = demoEt * side; // the force of a unit strain on a node
    Real worst = 0;
    for (int k = 0; k < 20; ++k) {
        const Matrix3r r = rotation(M_PI * (k + 1) / 20, Vector3r(u(rng), u(rng), u(rng)));
        const Vector3r c = 0.05 * Vector3r(u(rng), u(rng), u(rng));
        for (int i = 0; i < s.numNodes(); ++i)
            s.setPosition(i, r * m.nodes[i] + c);
        s.computeForces();
        for (const Vector3r& f : s.forces())
            worst = std::max(worst, f.norm() / scale);
        EXPECT_LT(s.elasticEnergy(), 1e-24 * demoEt * demoHeight * demoRadius);
    }
    std::printf("[ measured ] rigid motion: largest node force / (Et side) = %.2e\n", worst);
    EXPECT_LT(worst, 1e-12);

    // Deformed: every node moved by up to 10 % of a side.
    std::vector<Vector3r> x(m.nodes.size());
    for (std::size_t i = 0; i < x.size(); ++i)
        x[i] = m.nodes[i] + 0.1 * side * Vector3r(u(rng), u(rng), u(rng));
    for (int i = 0; i < s.numNodes(); ++i)
        s.setPosition(i, x[i]);
    s.computeForces();
    const std::vector<Vector3r> f0 = s.forces();
    Vector3r sum = Vector3r::Zero(), moment = Vector3r::Zero();
    Real largest = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sum += f0[i];
        moment += x[i].cross(f0[i]);
        largest = std::max(largest, f0[i].norm());
    }
    ASSERT_GT(largest, 1e-3 * scale);
    EXPECT_LT(sum.norm(), 1e-13 * largest * x.size());
    EXPECT_LT(moment.norm(), 1e-13 * largest * demoHeight * x.size());
    const Matrix3r r = rotation(2.0, Vector3r(0.3, -1, 0.5));
    const Vector3r c(0.01, -0.02, 0.03);
    for (int i = 0; i < s.numNodes(); ++i)
        s.setPosition(i, r * x[i] + c);
    s.computeForces();
    Real objectivity = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        objectivity = std::max(objectivity, (s.forces()[i] - r * f0[i]).norm() / largest);
    std::printf("[ measured ] deformed and rotated: largest |f(Rx+c) - R f(x)| / max|f| = %.2e\n",
                objectivity);
    EXPECT_LT(objectivity, 1e-12);
}

namespace {
// A free-ended cylinder (radius demoRadius, height demoHeight, nCirc nodes a ring) under an internal
// pressure giving a hoop strain of 1e-4, relaxed with damping 0.3 at half the critical step until no
// node's force exceeds 1e-7 of a node's pressure load. Relative errors against the thin shell.
struct Inflated {
    int steps;
    Real radial;         // mean radial strain / (p r / Et) - 1, r the reference node radius
    Real radialSpread;   // largest minus smallest node radial strain, over p r / Et
    Real axial;          // axial strain (mean end ring heights) / (-nu p r / Et) - 1
    Real hoop;           // hoop resultant / (p r) - 1, r the current mean node radius
    Real axialResultant; // axial resultant / (p r)
};

Inflated inflate(int nCirc, Real nu) {
    const SheetMesh m = cylinderSheet(demoRadius, demoHeight, nCirc);
    ElasticSheet s = sheetOf(m, demoEt, nu, demoNodeMass);
    EXPECT_EQ(s.windingSense(Vector3r::Zero(), Vector3r::UnitZ()), 1);
    const Real hoop = 1e-4;
    const Real p = hoop * demoEt / demoRadius;
    s.setPressure(-p); // internal: on the back of the outward-wound faces
    s.setDamping(0.3);
    const Real dt = 0.5 * s.criticalTimeStep();
    const Real side = 2 * demoRadius * std::sin(M_PI / nCirc);
    const Real nodeLoad = p * side * side * std::sqrt(3.0) / 2;
    Inflated out{};
    Real residual = 0;
    for (out.steps = 0; out.steps < 400000; ++out.steps) {
        s.step(dt);
        if (out.steps % 100 == 0) {
            residual = 0;
            for (const Vector3r& f : s.forces())
                residual = std::max(residual, f.norm());
            if (residual < 1e-7 * nodeLoad) break;
        }
    }
    EXPECT_LT(residual, 1e-7 * nodeLoad) << "not in equilibrium after " << out.steps << " steps";
    Real radial = 0, lo = 1e300, hi = -1e300;
    for (const Vector3r& x : s.positions()) {
        const Real e = std::hypot(x.x(), x.y()) / demoRadius - 1;
        radial += e;
        lo = std::min(lo, e), hi = std::max(hi, e);
    }
    radial /= s.numNodes();
    auto meanZ = [&](int ring) {
        Real z = 0;
        for (int i : m.ring(ring))
            z += s.positions()[i].z();
        return z / m.nCirc;
    };
    const Real axial = (meanZ(m.nRings - 1) - meanZ(0)) / demoHeight - 1;
    const ElasticSheet::CylinderStress n = s.cylinderStress(Vector3r::Zero(), Vector3r::UnitZ());
    const Real pr = p * demoRadius * (1 + radial);
    out.radial = radial / hoop - 1;
    out.radialSpread = (hi - lo) / hoop;
    out.axial = axial / (-nu * hoop) - 1;
    out.hoop = n.hoop / pr - 1;
    out.axialResultant = n.axial / pr;
    std::printf(
        "[ measured ] nCirc %d, nu %.2f, %d steps: radial strain / (p r / Et) - 1 = %.2e (spread %.1e), "
        "axial / (-nu hoop) - 1 = %.2e, hoop resultant / (p r) - 1 = %.2e, axial resultant / (p r) = "
        "%.2e\n",
        nCirc, nu, out.steps, out.radial, out.radialSpread, out.axial, out.hoop, out.axialResultant);
    return out;
}
} // namespace

// 3. The demo's free-ended cylinder (22 nodes a ring, 17 rings, 374 nodes) under an internal
// pressure small enough for a linear response (hoop strain 1e-4), relaxed with damping to static
// equilibrium: the radial strain is p r / (E t), r the reference node radius (the current one is
// 1e-4 larger), and the axial strain -nu times it, within 1 %; the hoop resultant is p r (current
// r) and the axial one vanishes. What is left is the faceting of the 22-gon (the faces lie inside
// the node circle by O((pi / nCirc)^2)): doubling nCirc divides it by about 4.
TEST(ElasticSheet, FreeCylinderUnderInternalPressureExpandsByTheThinShellResult) {
    ASSERT_EQ(cylinderSheet(demoRadius, demoHeight, demoCirc).nodes.size(), 374u);
    for (const Real nu : {0.3, 0.45}) {
        const Inflated r = inflate(demoCirc, nu);
        EXPECT_LT(std::abs(r.radial), 0.01) << nu;
        EXPECT_LT(r.radialSpread, 1e-3) << nu; // no end effect: free ends stay free
        EXPECT_LT(std::abs(r.axial), 0.01) << nu;
        EXPECT_LT(std::abs(r.hoop), 0.01) << nu;
        EXPECT_LT(std::abs(r.axialResultant), 0.01) << nu;
    }
    const Inflated coarse = inflate(demoCirc, 0.3), fine = inflate(2 * demoCirc, 0.3);
    EXPECT_LT(std::abs(fine.radial), 0.3 * std::abs(coarse.radial));
    EXPECT_LT(std::abs(fine.hoop), 0.3 * std::abs(coarse.hoop));
}

// 4. A closed membrane (the demo cylinder with two fan caps) under a uniform pressure, at random
// deformed configurations: the pressure forces sum to zero, and their moment too, to rounding. The
// sheet's reference is each deformed configuration, so its elastic forces are zero and the sum is
// the pressure's alone.
TEST(ElasticSheet, PressureOnAClosedMembraneHasNoResultant) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    const SheetMesh m = closedCylinder(demoRadius, demoHeight, demoCirc);
    const Real p = 1e5;
    Real worstForce = 0, worstMoment = 0;
    for (int k = 0; k < 10; ++k) {
        const Matrix3r r = rotation(u(rng) * M_PI, Vector3r(u(rng), u(rng), u(rng)));
        const Vector3r c = 0.1 * Vector3r(u(rng), u(rng), u(rng));
        std::vector<Vector3r> x(m.nodes.size());
        for (std::size_t i = 0; i < x.size(); ++i)
            x[i] = r * (m.nodes[i] + 0.2 * demoRadius * k / 9 * Vector3r(u(rng), u(rng), u(rng))) + c;
        ElasticSheet s(x, m.triangles, std::vector<Real>(x.size(), demoNodeMass), demoEt, 0.3);
        s.setPressure(p);
        s.computeForces();
        Real area = 0;
        Vector3r centre = Vector3r::Zero();
        for (const Vector3r& xi : x)
            centre += xi / x.size();
        for (int t = 0; t < s.numTriangles(); ++t) {
            const std::array<int, 3>& n = s.triangle(t);
            area += 0.5 * (x[n[1]] - x[n[0]]).cross(x[n[2]] - x[n[0]]).norm();
        }
        Vector3r sum = Vector3r::Zero(), moment = Vector3r::Zero();
        for (std::size_t i = 0; i < x.size(); ++i) {
            sum += s.forces()[i];
            moment += (x[i] - centre).cross(s.forces()[i]);
        }
        worstForce = std::max(worstForce, sum.norm() / (p * area));
        worstMoment = std::max(worstMoment, moment.norm() / (p * area * demoHeight));
    }
    std::printf("[ measured ] closed membrane: |sum f| / (p A) = %.2e, |moment| / (p A H) = %.2e\n",
                worstForce, worstMoment);
    EXPECT_LT(worstForce, 1e-12);
    EXPECT_LT(worstMoment, 1e-12);
}

namespace {
// A square patch, edges clamped, interior displaced in plane by a smooth bump and released.
struct Release {
    Real e0;       // energy at release [J]
    Real maxDrift; // largest |E - E0| / E0 over the run, E at whole steps (on-step velocity)
    Real finalE;   // energy at the end [J]
};

Release release(Real damping, int steps) {
    std::mt19937_64 rng(9);
    const Real l = 0.02;
    const Patch p = patch(9, 9, l, l, 0.2, Matrix3r::Identity(), rng);
    ElasticSheet s = sheetOf(p.mesh, 100, 0.3, 1e-5);
    for (int j = 0; j < p.ny; ++j)
        for (int i = 0; i < p.nx; ++i) {
            const int n = p.id(i, j);
            if (i == 0 || j == 0 || i == p.nx - 1 || j == p.ny - 1) {
                s.setFixed(n, true);
                continue;
            }
            const Vector3r X = p.local[n];
            const Real b = std::sin(M_PI * X.x() / l) * std::sin(M_PI * X.y() / l);
            s.setPosition(n, X + 0.02 * l * b * Vector3r(1, 0.5, 0));
        }
    s.setDamping(damping);
    const Real dt = 0.5 * s.criticalTimeStep();
    Release out;
    out.e0 = s.elasticEnergy();
    out.maxDrift = 0;
    std::vector<Vector3r> vBefore;
    Real e = out.e0;
    for (int k = 0; k < steps; ++k) {
        const Real elastic = s.elasticEnergy(); // at x_k
        vBefore = s.velocities();               // v_{k-1/2}
        s.step(dt);
        Real kinetic = 0; // with v_k = (v_{k-1/2} + v_{k+1/2}) / 2
        for (int i = 0; i < s.numNodes(); ++i)
            kinetic += 0.5 * s.masses()[i] * (0.5 * (vBefore[i] + s.velocities()[i])).squaredNorm();
        // The release itself: v_{-1/2} = 0 is not the on-step velocity of a leapfrog at rest.
        e = elastic + (k == 0 ? 0 : kinetic);
        out.maxDrift = std::max(out.maxDrift, std::abs(e - out.e0) / out.e0);
    }
    out.finalE = e;
    return out;
}
} // namespace

// 5. Dynamic sanity at half the critical step estimate: a stretched, released sheet with damping 0
// keeps its energy (kinetic + elastic) within 0.5 % over 400 steps (the leapfrog's bounded
// oscillation, of order (omega dt)^2); with NewtonIntegrator's damping 0.3 it loses most of it.
TEST(ElasticSheet, ReleasedSheetConservesEnergyUndampedAndLosesItDamped) {
    const Release free = release(0, 400), damped = release(0.3, 400);
    std::printf(
        "[ measured ] undamped: largest energy drift %.2e of E0; damped 0.3: E/E0 = %.2e after 400 steps\n",
        free.maxDrift, damped.finalE / damped.e0);
    EXPECT_LT(free.maxDrift, 5e-3);
    EXPECT_LT(damped.finalE, 0.1 * damped.e0);
}

// The integrator is NewtonIntegrator's: a = F/m, a_i scaled by 1 - damping sign(a_i (v_i + a_i dt/2)),
// v += a dt, x += v dt; a clamped node moves by its own velocity. Components chosen so that the sign
// of the on-step velocity differs from the half-step one's (y) and the force opposes the motion (z).
TEST(ElasticSheet, StepFollowsNewtonIntegratorsDampingConvention) {
    const std::vector<Vector3r> x{Vector3r(0, 0, 0), Vector3r(1, 0, 0), Vector3r(0, 1, 0)};
    ElasticSheet s(x, {{0, 1, 2}}, {2.0, 1.0, 1.0}, 1e-9, 0.3);
    s.setFixed(1, true);
    s.setFixed(2, true);
    const Vector3r v0(0.3, -0.001, 0.2), vFixed(0.5, 0, -0.25);
    s.setVelocity(0, v0);
    s.setVelocity(2, vFixed);
    s.setDamping(0.4);
    const Real dt = 0.01;
    s.addNodeForce(0, Vector3r(1, 1, -2));
    s.addNodeForce(1, Vector3r(5, 5, 5)); // on a clamped node: a reaction, no motion
    s.step(dt);
    const Vector3r a(0.5 * 0.6, 0.5 * 0.6, -1 * 1.4);
    EXPECT_LT((s.velocities()[0] - (v0 + dt * a)).norm(), 1e-14);
    EXPECT_LT((s.positions()[0] - (x[0] + dt * (v0 + dt * a))).norm(), 1e-14);
    EXPECT_EQ(s.positions()[1], x[1]);
    EXPECT_LT((s.positions()[2] - (x[2] + dt * vFixed)).norm(), 1e-15);
    EXPECT_LT((s.forces()[1] - Vector3r(5, 5, 5)).norm(), 1e-12);
    // The external forces were used once.
    s.setVelocity(0, Vector3r::Zero());
    s.setPosition(0, x[0]);
    s.setPosition(2, x[2]);
    s.step(dt);
    EXPECT_LT(s.forces()[0].norm(), 1e-12);
}

// The critical step estimate: a leapfrog at the estimate stays bounded for 3000 undamped steps
// from a random perturbation, and one at 1.05 times the critical step measured by power iteration
// on M^-1 K grows without bound; the estimate is within a factor 3 of that critical step.
TEST(ElasticSheet, CriticalStepEstimateIsStableAndNotFarBelowTheTrueOne) {
    const SheetMesh m = cylinderSheet(demoRadius, demoHeight, demoCirc);
    ElasticSheet s = sheetOf(m, demoEt, 0.3, demoNodeMass);
    const int n = s.numNodes();
    const Real side = 2 * demoRadius * std::sin(M_PI / demoCirc);
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(-1, 1);
    // Power iteration on M^-1/2 K M^-1/2, K v by central differences of the forces at the reference.
    std::vector<Vector3r> y(n), ky(n);
    for (Vector3r& v : y)
        v = Vector3r(u(rng), u(rng), u(rng));
    Real lambda = 0;
    const Real h = 1e-6 * side;
    for (int it = 0; it < 3000; ++it) {
        Real norm = 0;
        for (const Vector3r& v : y)
            norm += v.squaredNorm();
        norm = std::sqrt(norm);
        for (int i = 0; i < n; ++i)
            s.setPosition(i, m.nodes[i] + h * y[i] / norm / std::sqrt(s.masses()[i]));
        s.computeForces();
        for (int i = 0; i < n; ++i)
            ky[i] = s.forces()[i];
        for (int i = 0; i < n; ++i)
            s.setPosition(i, m.nodes[i] - h * y[i] / norm / std::sqrt(s.masses()[i]));
        s.computeForces();
        Real rq = 0;
        for (int i = 0; i < n; ++i) {
            ky[i] = -(ky[i] - s.forces()[i]) / (2 * h) / std::sqrt(s.masses()[i]);
            rq += ky[i].dot(y[i]) / norm;
        }
        lambda = rq; // y^T A y / |y|^2, with ky = A y / |y|
        y = ky;
    }
    const Real dtTrue = 2 / std::sqrt(lambda), dtEstimate = s.criticalTimeStep();
    std::printf("[ measured ] critical step: estimate %.4g s, power iteration %.4g s, ratio %.3f\n",
                dtEstimate, dtTrue, dtEstimate / dtTrue);
    EXPECT_LE(dtEstimate, dtTrue);
    EXPECT_GT(dtEstimate, dtTrue / 3);
    auto growth = [&](Real dt) {
        ElasticSheet r = sheetOf(m, demoEt, 0.3, demoNodeMass);
        std::mt19937_64 g(4);
        for (int i = 0; i < n; ++i)
            r.setPosition(i, m.nodes[i] + 1e-6 * side * Vector3r(u(g), u(g), u(g)));
        const Real e0 = r.elasticEnergy();
        Real e = 0;
        for (int k = 0; k < 3000 && std::isfinite(e); ++k) {
            r.step(dt);
            e = std::max(e, r.elasticEnergy());
        }
        return e / e0;
    };
    const Real stable = growth(dtEstimate), unstable = growth(1.05 * dtTrue);
    std::printf(
        "[ measured ] largest elastic energy / initial over 3000 steps: %.3g at the estimate, %.3g at "
        "1.05 x critical\n",
        stable, unstable);
    EXPECT_LT(stable, 10);
    EXPECT_TRUE(!std::isfinite(unstable) || unstable > 1e6);
}

// The facet force helper keeps the resultant and the moment of a force applied on the triangle.
TEST(ElasticSheet, FacetForceKeepsResultantAndMoment) {
    const std::vector<Vector3r> x{Vector3r(0, 0, 0), Vector3r(2, 0, 0), Vector3r(0, 1, 0.5)};
    ElasticSheet s(x, {{0, 1, 2}}, {1.0, 1.0, 1.0}, 1e-9, 0.3);
    const Vector3r q = 0.2 * x[0] + 0.5 * x[1] + 0.3 * x[2], F(0.3, -2, 1);
    s.addFacetForce(0, q, F);
    s.computeForces();
    Vector3r sum = Vector3r::Zero(), moment = Vector3r::Zero();
    for (int i = 0; i < 3; ++i)
        sum += s.forces()[i], moment += x[i].cross(s.forces()[i]);
    EXPECT_LT((sum - F).norm(), 1e-14);
    EXPECT_LT((moment - q.cross(F)).norm(), 1e-14);
}

// cylinderSheet is membrane.py's layout: node j nCirc + i at angle 2 pi (i + j/2) / nCirc, the
// same triangles, wound outward; the demo's 374 nodes and the paper's 1,170 nodes, 2,262 triangles.
TEST(ElasticSheet, CylinderSheetIsTheGridpfacetLayout) {
    const SheetMesh m = cylinderSheet(demoRadius, demoHeight, demoCirc, Vector3r(1, 2, 3));
    EXPECT_EQ(m.nRings, 17);
    EXPECT_EQ(m.nodes.size(), 374u);
    EXPECT_EQ(m.triangles.size(), 2u * 16 * 22);
    for (int j = 0; j < m.nRings; ++j)
        for (int i = 0; i < m.nCirc; ++i) {
            const Real a = 2 * M_PI * (i + 0.5 * j) / m.nCirc;
            const Vector3r x = Vector3r(1, 2, 3) + Vector3r(demoRadius * std::cos(a),
                                                            demoRadius * std::sin(a), j * demoHeight / 16);
            EXPECT_LT((m.nodes[m.ring(j)[i]] - x).norm(), 1e-15);
        }
    EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 1, 22}));
    EXPECT_EQ(m.triangles[1], (std::array<int, 3>{1, 23, 22}));
    EXPECT_EQ(m.triangles[43], (std::array<int, 3>{0, 22, 43})); // the last segment wraps round
    ElasticSheet s = sheetOf(m, demoEt, 0.3, demoNodeMass);
    EXPECT_EQ(s.windingSense(Vector3r(1, 2, 3), Vector3r::UnitZ()), 1);
    // Nearly equilateral: edges within 10 % of the ring chord.
    const Real side = 2 * demoRadius * std::sin(M_PI / demoCirc);
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR((m.nodes[t[k]] - m.nodes[t[(k + 1) % 3]]).norm() / side, 1, 0.1);
    // The paper's: 39 nodes a ring, 29 rows.
    const Real r = 0.035, paperSide = 2 * r * std::sin(M_PI / 39);
    const SheetMesh paper = cylinderSheet(r, 29 * paperSide * std::sqrt(3.0) / 2, 39);
    EXPECT_EQ(paper.nodes.size(), 1170u);
    EXPECT_EQ(paper.triangles.size(), 2262u);
}

// 6. Bad input is refused where it enters, by name.
TEST(ElasticSheet, BadInputIsRefusedByName) {
    const std::vector<Vector3r> x{Vector3r(0, 0, 0), Vector3r(1, 0, 0), Vector3r(0, 1, 0), Vector3r(1, 1, 0)};
    const std::vector<std::array<int, 3>> t{{0, 1, 2}, {1, 3, 2}};
    const std::vector<Real> m(4, 1.0);
    expectThrowNaming([&] { ElasticSheet(x, t, m, -1, 0.3); }, "sheetStiffness");
    expectThrowNaming([&] { ElasticSheet(x, t, m, 0, 0.3); }, "sheetStiffness");
    expectThrowNaming([&] { ElasticSheet(x, t, m, NAN, 0.3); }, "sheetStiffness");
    expectThrowNaming([&] { ElasticSheet(x, t, m, 1, 0.5); }, "poisson");
    expectThrowNaming([&] { ElasticSheet(x, t, m, 1, -1); }, "poisson");
    expectThrowNaming([&] { ElasticSheet(x, t, m, 1, NAN); }, "poisson");
    expectThrowNaming([&] { ElasticSheet(x, t, {1, 1, 0, 1}, 1, 0.3); }, "mass of node 2");
    expectThrowNaming([&] { ElasticSheet(x, t, {1, 1, 1}, 1, 0.3); }, "masses");
    expectThrowNaming(
        [&] {
            ElasticSheet(x, {{0, 1, 2}, {1, 4, 2}}, m, 1, 0.3);
        },
        "node index 4 out of range");
    expectThrowNaming([&] { ElasticSheet(x, {{0, 1, -1}}, m, 1, 0.3); }, "node index -1 out of range");
    expectThrowNaming([&] { ElasticSheet(x, {{0, 1, 1}}, m, 1, 0.3); }, "repeats a node");
    std::vector<Vector3r> flat = x;
    flat[2] = Vector3r(0.5, 1e-10, 0);
    expectThrowNaming([&] { ElasticSheet(flat, t, m, 1, 0.3); }, "triangle 0 is degenerate");
    expectThrowNaming([&] { ElasticSheet(x, {{0, 1, 2}, {1, 2, 3}}, m, 1, 0.3); }, "winding");
    std::vector<Vector3r> bad = x;
    bad[1].x() = NAN;
    expectThrowNaming([&] { ElasticSheet(bad, t, m, 1, 0.3); }, "node 1 position");
    ElasticSheet s(x, t, m, 1, 0.3);
    expectThrowNaming([&] { s.setFixed(4, true); }, "node 4 out of range");
    expectThrowNaming([&] { s.addNodeForce(-1, Vector3r::Zero()); }, "node -1 out of range");
    expectThrowNaming([&] { s.addNodeForce(0, Vector3r(NAN, 0, 0)); }, "force on node 0");
    expectThrowNaming([&] { s.addFacetForce(2, Vector3r::Zero(), Vector3r::Zero()); },
                      "triangle 2 out of range");
    expectThrowNaming([&] { s.setPosition(0, Vector3r(INFINITY, 0, 0)); }, "position of node 0");
    expectThrowNaming([&] { s.setVelocity(9, Vector3r::Zero()); }, "node 9 out of range");
    expectThrowNaming([&] { s.setPressure(NAN); }, "pressure");
    expectThrowNaming([&] { s.setDamping(1); }, "damping");
    expectThrowNaming([&] { s.setDamping(-0.1); }, "damping");
    expectThrowNaming([&] { s.step(0); }, "dt");
    expectThrowNaming([&] { s.step(NAN); }, "dt");
    expectThrowNaming([&] { s.elementStress(2); }, "triangle 2 out of range");
    expectThrowNaming([&] { s.windingSense(Vector3r::Zero(), Vector3r::Zero()); }, "non-zero direction");
    expectThrowNaming([&] { cylinderSheet(-1, 1, 12); }, "nodeRadius");
    expectThrowNaming([&] { cylinderSheet(1, 0, 12); }, "height");
    expectThrowNaming([&] { cylinderSheet(1, 1, 5); }, "nCirc");
    expectThrowNaming([&] { cylinderSheet(1, 1, 12).ring(5); }, "ring 5 out of range");
}
