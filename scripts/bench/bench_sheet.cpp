// Benchmark of pe::ElasticSheet: the cost of one membrane step (element forces, cell pressure on the
// current faces, NewtonIntegrator-style integration of the free nodes, end rings clamped and moved
// as platens would move them) in ns per triangle per step and us per step, for
//   demo:  scripts/triaxialMembrane.py's membrane (radius 0.011 m, height 0.043 m, 22 nodes a ring:
//          374 nodes, 704 triangles);
//   paper: the paper's membrane (1,170 nodes, 2,262 triangles: 39 nodes a ring, 29 rows).
// Against it, what YADE's gridpfacet membrane of the demo costs per step today (issue 21's profile:
// the InteractionLoop over the node links, 20.6 s over 32,384 steps = 636 us/step, before
// NewtonIntegrator over its 374 nodes). Also counts heap allocations inside the timed loop (must be
// 0). Single thread; the fastest of several repetitions.
// Usage: bench_sheet [csv path, default bench_sheet.csv]
#include "AllocationCounter.hpp"
#include "engine/ElasticSheet.hpp"
#include "engine/SheetMeshes.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

using namespace pe;

namespace {

constexpr Real yadeLinksUsPerStep = 20.6e6 / 32384; // issue 21: InteractionLoop of the demo's node links

struct Result {
    const char* name;
    int nodes, triangles, steps;
    Real usPerStep, nsPerTriangle;
    long allocs;
};

Result run(const char* name, Real radius, Real height, int nCirc, Real nodeMass) {
    const SheetMesh m = cylinderSheet(radius, height, nCirc);
    ElasticSheet s(m.nodes, m.triangles, std::vector<Real>(m.nodes.size(), nodeMass), 100, 0.45);
    const std::vector<int> bottom = m.ring(0), top = m.ring(m.nRings - 1);
    for (int i : bottom)
        s.setFixed(i, true);
    for (int i : top) {
        s.setFixed(i, true);
        s.setVelocity(i, Vector3r(0, 0, -1e-3)); // the top platen pressing down
    }
    s.setPressure(100e3 * 1e-4); // a small cell pressure: the sheet stays near its reference
    s.setDamping(0.3);
    const Real dt = 0.5 * s.criticalTimeStep();
    const int steps = 20000;
    for (int k = 0; k < 1000; ++k) // warm up
        s.step(dt);
    double best = 1e300;
    long allocs = 0;
    for (int rep = 0; rep < 5; ++rep) {
        const long a0 = allocations.load();
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < steps; ++k) {
            // what a caller does each step: a contact force on a few triangles, then the step
            s.addFacetForce(k % s.numTriangles(), s.positions()[s.triangle(k % s.numTriangles())[0]],
                            Vector3r(1e-4, 0, 0));
            s.step(dt);
        }
        const double us =
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
        allocs += allocations.load() - a0;
        best = std::min(best, us / steps);
    }
    for (const Vector3r& x : s.positions())
        if (!x.allFinite()) {
            std::fprintf(stderr, "bench_sheet: %s went unstable\n", name);
            std::exit(1);
        }
    return {name, s.numNodes(), s.numTriangles(), steps, best, 1e3 * best / s.numTriangles(), allocs};
}

} // namespace

int main(int argc, char** argv) {
    const char* csvPath = argc > 1 ? argv[1] : "bench_sheet.csv";
    const Real nodeMass = 2650 * M_PI / 6 * 27e-9; // the demo's: a smallest pebble's
    const Real paperR = 0.035, paperSide = 2 * paperR * std::sin(M_PI / 39);
    const Result rows[] = {
        run("demo", 0.011 + 1.5e-4, 0.043, 22, nodeMass),
        run("paper", paperR, 29 * paperSide * std::sqrt(3.0) / 2, 39, nodeMass),
    };
    FILE* csv = std::fopen(csvPath, "w");
    if (!csv) {
        std::perror(csvPath);
        return 1;
    }
    std::fprintf(
        csv, "mesh,nodes,triangles,steps,us_per_step,ns_per_triangle_step,allocs,yade_links_us_per_step\n");
    std::printf("%-6s %6s %9s %12s %16s %7s %26s\n", "mesh", "nodes", "triangles", "us/step",
                "ns/triangle/step", "allocs", "vs YADE links (636 us/step)");
    bool clean = true;
    for (const Result& r : rows) {
        // YADE's figure is the demo's membrane only.
        char versus[32] = "-";
        if (r.nodes == 374)
            std::snprintf(versus, sizeof versus, "%.0fx faster", yadeLinksUsPerStep / r.usPerStep);
        std::printf("%-6s %6d %9d %12.2f %16.1f %7ld %26s\n", r.name, r.nodes, r.triangles, r.usPerStep,
                    r.nsPerTriangle, r.allocs, versus);
        std::fprintf(csv, "%s,%d,%d,%d,%.4f,%.3f,%ld,%.1f\n", r.name, r.nodes, r.triangles, r.steps,
                     r.usPerStep, r.nsPerTriangle, r.allocs, yadeLinksUsPerStep);
        clean = clean && r.allocs == 0;
    }
    std::fclose(csv);
    std::printf("raw numbers: %s\n", csvPath);
    if (!clean) {
        std::fprintf(stderr, "bench_sheet: heap allocations inside the timed loop\n");
        return 1;
    }
    return 0;
}
