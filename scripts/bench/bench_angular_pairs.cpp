// Angular poly-ellipsoid pair contacts (Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom): time per
// contact, warm and cold, at mesh levels 0..3, for separated, touching and penetrating pairs, as ratios
// to sphere-sphere and to the smooth pair (Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom) timed in the same
// run, with the error against the exact reference (CGAL's hull of all vertex differences).
//
//   bench_angular_pairs [configurations per class and level = 200] [csv = build/bench/angular_pairs.csv]
//   bench_angular_pairs --sweep N [csv = build/bench/angular_sweep.csv] [levels = 0123, any of 01234] [skip =
//   0]
//
// Timed: the functor on the pair after a small motion (1e-5 of the size, 1e-5 rad) from a solved pose,
// cold (no warm start) and warm (the previous call's AngularContactWarm); the median over
// configurations of the per-call time. Classes (verification/AngularScenarios.hpp): separated (gaps
// 1e-6..1 of the size, bound rejections included, as an engine meets them), touching (|gap| 1e-12..1e-9),
// penetrating (vertex-face, edge-edge, face-face and deep in turn). The smooth pair gets the same semi-
// axes and poses (its particles circumscribe the angular ones, so it overlaps more) and its previous
// normal as warm start; sphere-sphere is that functor on two spheres of radius 0.6 overlapping by 0.01..
// Errors (of the cold answer, relative to the smaller least semi-axis; normals in rad, compared where the
// reference resolves them) on all configurations at levels 0..2 and on every fourth at level 3 (its
// hulls have 66564 points). --sweep: the accuracy sweep alone, N configurations per level (split evenly
// over the seven classes of AngularScenarios) at the levels named, no timing (the reference takes
// ~0.1, 0.5, 4, 15, 50 ms per configuration at levels 0..4, the last two on the filtered hull of
// verification/MinkowskiVertexFilter.hpp; skip: configurations of each class drawn and passed over
// first, so that runs side by side cover disjoint parts of one sequence); failures = converged but off by
// more than 1e-10 of the size in depth or 1e-8 rad in normal, or the contact reported wrong; unconverged
// counted apart.
#include "BenchTiming.hpp"
#include "geom/Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"
#include "verification/AngularScenarios.hpp"
#include "verification/PolytopeMtdReference.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

using namespace pe;
namespace as = pe::angular_scenario;

using pe::bench::median;
using pe::bench::nsPerCall;

namespace {

Real angle(const Vector3r& a, const Vector3r& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

volatile double sink;

Pose poseOf(const Vector3r& c, const Eigen::Quaterniond& q) {
    return {c, q, c};
}

struct Errors {
    Real maxDe = 0, maxNe = 0;
    int compared = 0, failures = 0, unconverged = 0, rejected = 0, n = 0;
    void add(const as::Config& c, const ScGeom& g, bool contact) {
        ++n;
        if (!g.converged) {
            ++unconverged;
            return;
        }
        const auto ref =
            reference::polytopeMtdReference(as::worldVertices(*c.A, c.posA, c.oriA),
                                            as::worldVertices(*c.B, c.posB, c.oriB), 1e-11 * c.size, c.size);
        if (g.iterations == 0) { // a bound rejection: minus a lower bound of the gap
            ++rejected;
            failures += !(ref.depth < 0 && g.penetrationDepth < 0 &&
                          g.penetrationDepth >= ref.depth - 1e-14 * c.size);
            return;
        }
        const Real de = std::abs(g.penetrationDepth - ref.depth) / c.size;
        Real ne = M_PI;
        for (const auto& m : ref.normals)
            ne = std::min(ne, angle(m, g.normal));
        maxDe = std::max(maxDe, de);
        if (ref.normalComparable) {
            ++compared;
            maxNe = std::max(maxNe, ne);
        }
        failures += !(de <= 1e-10) || (ref.normalComparable && !(ne <= 1e-8)) ||
                    contact != (ref.depth > 0 && g.penetrationDepth > 0);
    }
};

int sweep(int perLevel, const std::string& csvPath, const std::string& levels, int skipPerClass) {
    const int perClass = (perLevel + as::NumClasses - 1) / as::NumClasses;
    std::filesystem::create_directories(std::filesystem::path(csvPath).parent_path());
    std::ofstream csv(csvPath);
    csv << "level,class,configurations,max_depth_error,max_normal_error_rad,normals_compared,rejected_by_"
           "bound,"
           "failures,unconverged\n";
    std::printf("%5s %-12s %8s %10s %10s %8s %8s %8s %11s\n", "level", "class", "configs", "depth_err",
                "normal_err", "compared", "rejected", "failures", "unconverged");
    for (int level = 0; level <= 4; ++level) {
        if (levels.find(char('0' + level)) == std::string::npos) continue;
        std::mt19937_64 prng(900 + level);
        const as::Pool pool(prng, level, 16);
        for (int cls = 0; cls < as::NumClasses; ++cls) {
            std::mt19937_64 rng(1000 * level + cls);
            Errors e;
            for (int i = 0; i < skipPerClass; ++i)
                as::draw(cls, rng, pool);
            for (int i = 0; i < perClass; ++i) {
                const as::Config c = as::draw(cls, rng, pool);
                ScGeom g;
                const bool k = Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(
                    *c.A, poseOf(c.posA, c.oriA), *c.B, poseOf(c.posB, c.oriB), nullptr, g);
                e.add(c, g, k);
            }
            std::printf("%5d %-12s %8d %10.2e %10.2e %8d %8d %8d %11d\n", level, as::className(cls), e.n,
                        e.maxDe, e.maxNe, e.compared, e.rejected, e.failures, e.unconverged);
            std::fflush(stdout);
            csv << level << ',' << as::className(cls) << ',' << e.n << ',' << e.maxDe << ',' << e.maxNe << ','
                << e.compared << ',' << e.rejected << ',' << e.failures << ',' << e.unconverged << '\n';
        }
    }
    std::printf("csv: %s\n", csvPath.c_str());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::strcmp(argv[1], "--sweep") == 0)
        return sweep(argc > 2 ? std::stoi(argv[2]) : 100000,
                     argc > 3 ? argv[3] : "build/bench/angular_sweep.csv", argc > 4 ? argv[4] : "0123",
                     argc > 5 ? std::stoi(argv[5]) : 0);
    const int perClass = argc > 1 ? std::stoi(argv[1]) : 200;
    const std::string csvPath = argc > 2 ? argv[2] : "build/bench/angular_pairs.csv";
    std::filesystem::create_directories(std::filesystem::path(csvPath).parent_path());

    // Sphere-sphere yardstick.
    const PolyEllipsoid ball(0.6, 0.6, 0.6, 0.6, 0.6, 0.6);
    std::vector<double> sphereNs;
    {
        std::mt19937_64 rng(5);
        std::normal_distribution<double> g;
        for (int i = 0; i < 500; ++i) {
            const Vector3r p1(g(rng), g(rng), g(rng));
            const Vector3r p2 =
                p1 + Vector3r(g(rng), g(rng), g(rng)).normalized() * (1.2 - 0.01 * (1 + i % 10));
            const Pose a = poseOf(p1, Eigen::Quaterniond::Identity()),
                       b = poseOf(p2, Eigen::Quaterniond::Identity());
            sphereNs.push_back(nsPerCall([&] {
                ScGeom out;
                Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(ball, a, ball, b, nullptr, Ig2Params{}, out);
                sink = out.penetrationDepth;
            }));
        }
    }
    const double sphere = median(sphereNs);

    std::ofstream csv(csvPath);
    csv << "level,class,configurations,cold_ns,warm_ns,cold_per_sphere,warm_per_sphere,smooth_cold_ns,"
           "smooth_warm_ns,cold_per_smooth_cold,warm_per_smooth_warm,mean_iterations_cold,mean_iterations_"
           "warm,"
           "max_depth_error,max_normal_error_rad,errors_checked,failures,unconverged\n";
    std::printf("sphere-sphere: %.1f ns per contact\n", sphere);
    std::printf("%5s %-12s %7s %8s %8s %7s %7s %9s %9s %7s %7s %6s %6s %9s %9s %6s %4s %4s\n", "level",
                "class", "configs", "cold_ns", "warm_ns", "c/sph", "w/sph", "smooth_c", "smooth_w", "c/smth",
                "w/smth", "it_c", "it_w", "depth_err", "norm_err", "checked", "fail", "unc");
    const char* names[] = {"separated", "touching", "penetrating"};
    for (int level = 0; level <= 3; ++level) {
        std::mt19937_64 prng(500 + level);
        const as::Pool pool(prng, level, 16);
        for (int k = 0; k < 3; ++k) {
            std::mt19937_64 rng(70 + 10 * level + k);
            std::vector<double> cold, warm, smoothCold, smoothWarm;
            long itCold = 0, itWarm = 0;
            Errors e;
            for (int i = 0; i < perClass; ++i) {
                static const int penetrating[4] = {as::VertexFace, as::EdgeEdge, as::FaceFace, as::Deep};
                const int cls = k == 0 ? as::Separated : k == 1 ? as::Touching : penetrating[i % 4];
                const as::Config c0 = as::draw(cls, rng, pool);
                AngularContactWarm w0;
                ScGeom g0;
                Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(
                    *c0.A, poseOf(c0.posA, c0.oriA), *c0.B, poseOf(c0.posB, c0.oriB), &w0, g0);
                as::Config c = c0;
                c.posB += Vector3r(1e-5, -1e-5, 0.5e-5) * c.size;
                c.oriB = c0.oriB * Eigen::Quaterniond(Eigen::AngleAxisd(1e-5, Vector3r::UnitY()));
                const Pose pa = poseOf(c.posA, c.oriA), pb = poseOf(c.posB, c.oriB);
                ScGeom gc, gw;
                const bool contact =
                    Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(*c.A, pa, *c.B, pb, nullptr, gc);
                AngularContactWarm wTmp = w0;
                Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(*c.A, pa, *c.B, pb, &wTmp, gw);
                itCold += gc.iterations;
                itWarm += gw.iterations;
                cold.push_back(nsPerCall([&] {
                    ScGeom out;
                    Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(*c.A, pa, *c.B, pb, nullptr,
                                                                             out);
                    sink = out.penetrationDepth;
                }));
                warm.push_back(nsPerCall([&] {
                    ScGeom out;
                    AngularContactWarm w = w0;
                    Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(*c.A, pa, *c.B, pb, &w, out);
                    sink = out.penetrationDepth;
                }));
                const PolyEllipsoid sa(c.A->semiAxes()), sb(c.B->semiAxes());
                ScGeom s0;
                Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(
                    sa, poseOf(c0.posA, c0.oriA), sb, poseOf(c0.posB, c0.oriB), nullptr, Ig2Params{}, s0);
                const Vector3r sWarm = s0.normal;
                smoothCold.push_back(nsPerCall([&] {
                    ScGeom out;
                    Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(sa, pa, sb, pb, nullptr, Ig2Params{}, out);
                    sink = out.penetrationDepth;
                }));
                smoothWarm.push_back(nsPerCall([&] {
                    ScGeom out;
                    Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(sa, pa, sb, pb, &sWarm, Ig2Params{}, out);
                    sink = out.penetrationDepth;
                }));
                if (level < 3 || i % 4 == 0) e.add(c, gc, contact);
            }
            const double mc = median(cold), mw = median(warm), sc = median(smoothCold),
                         sw = median(smoothWarm);
            std::printf(
                "%5d %-12s %7d %8.0f %8.0f %7.1f %7.1f %9.0f %9.0f %7.2f %7.2f %6.2f %6.2f %9.2e %9.2e %6d "
                "%4d %4d\n",
                level, names[k], perClass, mc, mw, mc / sphere, mw / sphere, sc, sw, mc / sc, mw / sw,
                double(itCold) / perClass, double(itWarm) / perClass, e.maxDe, e.maxNe, e.n, e.failures,
                e.unconverged);
            std::fflush(stdout);
            csv << level << ',' << names[k] << ',' << perClass << ',' << mc << ',' << mw << ',' << mc / sphere
                << ',' << mw / sphere << ',' << sc << ',' << sw << ',' << mc / sc << ',' << mw / sw << ','
                << double(itCold) / perClass << ',' << double(itWarm) / perClass << ',' << e.maxDe << ','
                << e.maxNe << ',' << e.n << ',' << e.failures << ',' << e.unconverged << '\n';
        }
    }
    csv << "sphere-sphere,,500,," << sphere << ",,,,,,,,,,,,,\n";
    std::printf("csv: %s\n", csvPath.c_str());
    return 0;
}
