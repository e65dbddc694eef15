// Smooth-angular pair contacts (Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom): time per contact, warm
// and cold, at mesh levels 0..4, against the angular pair (A replaced by its AngularPolyEllipsoid of the
// same level) and the smooth pair (B replaced by its circumscribing PolyEllipsoid) on the same poses.
//
//   bench_smooth_angular [configurations per class and level = 100] [csv = build/bench/smooth_angular.csv]
//
// Timed: the functor on the pair after a small motion (1e-5 of the size, 1e-5 rad) from a solved pose,
// cold (no warm start) and warm (the previous call's warm start); the median over configurations of
// the per-call time. Classes (verification/SmoothAngularScenarios.hpp): vertex-, edge-, face-surface,
// shallow (half of them a hair apart), deep, separated (as the engine meets them: bound rejections
// included).
#include "BenchTiming.hpp"
#include "geom/Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"
#include "verification/SmoothAngularScenarios.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

using namespace pe;
namespace sas = pe::smooth_angular_scenario;

using pe::bench::median;
using pe::bench::nsPerCall;

namespace {

Pose poseOf(const Vector3r& c, const Eigen::Quaterniond& q) {
    return {c, q, c};
}

} // namespace

int main(int argc, char** argv) {
    const int n = argc > 1 ? std::max(1, std::atoi(argv[1])) : 100;
    const std::string csvPath = argc > 2 ? argv[2] : "build/bench/smooth_angular.csv";
    std::filesystem::create_directories(std::filesystem::path(csvPath).parent_path());
    std::ofstream csv(csvPath);
    csv << "level,class,configurations,smooth_angular_cold_ns,smooth_angular_warm_ns,angular_cold_ns,"
           "angular_warm_ns,smooth_cold_ns,smooth_warm_ns,not_converged\n";
    std::printf("%5s %-14s %7s | %-17s | %-17s | %-17s | %s\n", "level", "class", "configs",
                "smooth-angular ns", "angular-angular ns", "smooth-smooth ns", "unconverged");
    std::printf("%5s %-14s %7s | %8s %8s | %8s %8s | %8s %8s |\n", "", "", "", "cold", "warm", "cold", "warm",
                "cold", "warm");
    const Eigen::Quaterniond nudge(Eigen::AngleAxisd(1e-5, Vector3r(0.2, -0.5, 0.8).normalized()));
    for (int level = 0; level <= OctahedronMesh::maxLevel; ++level)
        for (int cls = 0; cls < sas::NumClasses; ++cls) {
            std::vector<double> t[6];
            long bad = 0;
            std::mt19937_64 rng(31 + 10 * level + cls);
            for (int i = 0; i < n; ++i) {
                sas::Config c = sas::draw(cls, level, rng);
                const AngularPolyEllipsoid Aang(c.A.semiAxes(), level);
                const PolyEllipsoid Bsm(c.B.semiAxes());
                const Pose pa = poseOf(c.posA, c.oriA), pb0 = poseOf(c.posB, c.oriB);
                const Pose pb = poseOf(c.posB + Vector3r(1, -1, 1) * 1e-5 * c.size, nudge * c.oriB);
                ScGeom g;
                AngularContactWarm w, w0;
                Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(c.A, pa, c.B, pb0, &w0, g);
                bad += !g.converged;
                t[0].push_back(nsPerCall([&] {
                    Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(c.A, pa, c.B, pb, nullptr, g);
                }));
                bad += !g.converged;
                t[1].push_back(nsPerCall([&] {
                    w = w0;
                    Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(c.A, pa, c.B, pb, &w, g);
                }));
                bad += !g.converged;
                AngularContactWarm v, v0;
                Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(Aang, pa, c.B, pb0, &v0, g);
                t[2].push_back(nsPerCall([&] {
                    Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(Aang, pa, c.B, pb, nullptr, g);
                }));
                t[3].push_back(nsPerCall([&] {
                    v = v0;
                    Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(Aang, pa, c.B, pb, &v, g);
                }));
                Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(c.A, pa, Bsm, pb0, nullptr, Ig2Params{}, g);
                const Vector3r warmN = g.normal;
                t[4].push_back(nsPerCall([&] {
                    Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(c.A, pa, Bsm, pb, nullptr, Ig2Params{}, g);
                }));
                t[5].push_back(nsPerCall([&] {
                    Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(c.A, pa, Bsm, pb, &warmN, Ig2Params{}, g);
                }));
            }
            double m[6];
            for (int k = 0; k < 6; ++k)
                m[k] = median(t[k]);
            const char* name = sas::className(cls);
            std::printf("%5d %-14s %7d | %8.0f %8.0f | %8.0f %8.0f | %8.0f %8.0f | %ld\n", level, name, n,
                        m[0], m[1], m[2], m[3], m[4], m[5], bad);
            csv << level << ',' << name << ',' << n;
            for (double x : m)
                csv << ',' << x;
            csv << ',' << bad << '\n';
        }
    std::printf("csv: %s\n", csvPath.c_str());
    return 0;
}
