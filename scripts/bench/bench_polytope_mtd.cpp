// Polytope MTD solver (pkg/geom/ConvexPolytopeMtd.hpp): accuracy against CGAL's hull of the
// Minkowski difference and run time, per configuration class.
//
//   bench_polytope_mtd [configurations per class = 100000] [csv = build/bench/polytope_mtd.csv]
//
// Shapes: 24 random hulls of points on ellipsoids (aspect up to 10:1, 6..1026 vertices, log-uniform,
// plus one of 1026), 8 boxes, 8 octahedra; classes and poses from verification/PolytopeScenarios.hpp.
// Errors are relative to the smaller inradius ("size"); normals are compared with every facet normal
// tying for the least within 1e-11 of the size (all of them where the minimum is unique), and skipped
// only where the reference itself cannot resolve the direction (separated through a hull edge or
// vertex at below 1e-6 of the size). failures = converged but non-finite, depth off by more than
// 1e-10 of the size, normal off by more than 1e-8 rad, or touching reported wrong (unreported);
// unconverged = solves that said converged == false (reported). Time: each solve
// repeated in a loop, the median over configurations of the per-call time (cold start, contact point
// included); allocations counted over all timed calls. The yardstick row times a sphere-sphere
// overlap test with a ScGeom-like fill (normal, depth, contact point) the same way.
#include "AllocationCounter.hpp"
#include "BenchTiming.hpp"
#include "geom/ConvexPolytopeMtd.hpp"
#include "verification/PolytopeMtdReference.hpp"
#include "verification/PolytopeScenarios.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

using namespace pe;
namespace ps = pe::polytope_scenario;

using pe::bench::median;
using pe::bench::nsPerCall;

namespace {

Real angle(const Vector3r& a, const Vector3r& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

volatile double sink;

} // namespace

int main(int argc, char** argv) {
    const int perClass = argc > 1 ? std::stoi(argv[1]) : 100000;
    const std::string csvPath = argc > 2 ? argv[2] : "build/bench/polytope_mtd.csv";
    std::filesystem::create_directories(std::filesystem::path(csvPath).parent_path());
    std::ofstream csv(csvPath);
    csv << "class,configurations,max_depth_error,max_normal_error_rad,normals_compared,unreported_failures,"
           "not_converged,median_ns,"
           "mean_iterations,max_iterations,patch_centroid_pct,allocations\n";
    std::mt19937_64 prng(2024);
    const ps::Pool pool(prng, 24, 1026);
    std::printf("%-12s %9s %12s %12s %9s %8s %11s %9s %8s %6s %8s %7s\n", "class", "configs", "depth_err",
                "normal_err", "compared", "failures", "unconverged", "median_ns", "mean_it", "max_it",
                "patch_%", "allocs");
    for (int cls = 0; cls < ps::NumClasses; ++cls) {
        std::mt19937_64 rng(77 + cls);
        Real maxDe = 0, maxNe = 0;
        int failures = 0, notConverged = 0, compared = 0, maxIt = 0, contacts = 0, patches = 0;
        long itSum = 0, allocs = 0;
        std::vector<double> ns;
        for (int i = 0; i < perClass; ++i) {
            const ps::Config c = ps::draw(cls, rng, pool);
            const PosedPolytope a(*c.A->shape, c.posA, c.oriA), b(*c.B->shape, c.posB, c.oriB);
            const PolytopeMtd r = convexPolytopeMtd(a, b);
            const auto ref = reference::polytopeMtdReference(ps::worldVertices(*c.A, c.posA, c.oriA),
                                                             ps::worldVertices(*c.B, c.posB, c.oriB),
                                                             1e-11 * c.size, c.size);
            const Real de = r.converged ? std::abs(r.depth - ref.depth) / c.size : 0;
            Real ne = r.converged ? M_PI : 0;
            for (const auto& m : ref.normals)
                ne = std::min(ne, angle(m, r.normal));
            maxDe = std::max(maxDe, de);
            if (ref.normalComparable && r.converged) {
                ++compared;
                maxNe = std::max(maxNe, ne);
            }
            notConverged += !r.converged;
            const bool bad =
                r.converged && (!std::isfinite(r.depth) || de > 1e-10 ||
                                (ref.normalComparable && ne > 1e-8) || r.touching != (ref.depth >= 0));
            if (bad && ++failures <= 5)
                std::fprintf(
                    stderr,
                    "FAIL %s #%d: converged %d depth %.17g ref %.17g size %g normal error %.3g %s/%s\n",
                    ps::className(cls), i, r.converged, r.depth, ref.depth, c.size, ne, c.A->kind.c_str(),
                    c.B->kind.c_str());
            itSum += r.iterations;
            maxIt = std::max(maxIt, r.iterations);
            if (r.depth > 0) {
                ++contacts;
                patches += r.rule == ContactPointRule::PatchCentroid;
            }
            // Timing on a subsample (the reference dominates the run time, not the solver).
            if (i % 10 == 0) {
                const long before = allocations;
                const double t = nsPerCall([&] { sink = convexPolytopeMtd(a, b).depth; });
                allocs += allocations - before;
                ns.push_back(t);
            }
        }
        const double med = median(ns), meanIt = double(itSum) / perClass;
        const double patchPct = contacts ? 100.0 * patches / contacts : 0;
        std::printf("%-12s %9d %12.2e %12.2e %9d %8d %11d %9.0f %8.2f %6d %8.1f %7ld\n", ps::className(cls),
                    perClass, maxDe, maxNe, compared, failures, notConverged, med, meanIt, maxIt, patchPct,
                    allocs);
        std::fflush(stdout);
        csv << ps::className(cls) << ',' << perClass << ',' << maxDe << ',' << maxNe << ',' << compared << ','
            << failures << ',' << notConverged << ',' << med << ',' << meanIt << ',' << maxIt << ','
            << patchPct << ',' << allocs << '\n';
    }
    // Yardstick: two spheres, overlap test and a ScGeom-like fill.
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g;
    std::vector<double> ns;
    for (int i = 0; i < 1000; ++i) {
        const Vector3r p1(g(rng), g(rng), g(rng)),
            p2 = p1 + Vector3r(g(rng), g(rng), g(rng)).normalized() * 1.9;
        const Real r1 = 1, r2 = 1;
        ns.push_back(nsPerCall([&] {
            const Vector3r d = p2 - p1;
            const Real dist = d.norm(), depth = r1 + r2 - dist;
            if (depth < 0) {
                sink = depth;
                return;
            }
            const Vector3r n = d / dist, point = p1 + n * (r1 - depth / 2);
            sink = n.x() + point.y() + depth;
        }));
    }
    std::printf("%-12s %9d %12s %12s %9s %8s %9.1f\n", "sphere-pair", 1000, "-", "-", "-", "-", median(ns));
    csv << "sphere-sphere,1000,,,,,," << median(ns) << ",,,,\n";
    std::printf("csv: %s\n", csvPath.c_str());
    return 0;
}
