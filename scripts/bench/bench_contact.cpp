// PE-PE contact benchmark: run time against error for each algorithm, tolerance, shape class and start.
//
//   bench_contact [csv = build/bench/contact.csv] [pairs per class = 2000]
//
// Pairs come from verification/ContactScenarios.hpp (overlaps 1e-9..0.5 of the least semi-axis,
// log-uniform; separated pairs with gaps 1e-9..1e-1 of it). Errors are against
// verification/ContactReference.hpp (long-double brute force) for overlaps and against the exact construction
// for gaps, relative to the smaller particle's least semi-axis; normals are compared only where the minimum
// is unique (second minimum more than 1e-8 of the scale above). Starts: cold (no previous normal); warm (the
// reference normal turned by 1e-6..1e-2 rad, log-uniform, as after one DEM step); separated (a separated pair
// with its previous separating normal turned the same way: the rejection cost); warm-dem and separated-dem
// (newton only: the same pairs with the normal turned as far as a contact normal turns in one step of
// the engine benchmark's deposition, scenario::demTurn, median 1e-6..1e-5 rad). failures = did not
// converge, non-finite, wrong side, or depth off by more than 1e-4 of the scale. mean_iterations and
// one_iteration_pct: Newton iterations per pair (ScGeom::iterations, each one Hessian model; 0 for a
// pair ended by its first g) and the share of pairs done within one. A row's time is bimodal in them
// (one model or two), so where one_iteration_pct is near 50 the median sits on the step between modes.
// Each pair is timed over a loop of repeated calls minus the timer's own cost, once in each of
// timingRounds rounds over every row, its fastest kept; median and 99th percentile are over pairs. The
// sphere-sphere rows time a plain inline test in the style of YADE's Ig2_Sphere_Sphere_ScGeom (full
// ScGeom fill for contacts) in the same rounds, as the yardstick.
// Then a stress run: 1e6 configurations (all classes), cold and warm, default tolerance, failures only.
#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"
#include "verification/ContactNewtonRaphson.hpp"
#include "verification/ContactReference.hpp"
#include "verification/ContactScenarios.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

using namespace pe;
using scenario::Config;
using scenario::ShapeClass;
using Clock = std::chrono::steady_clock;

namespace {

template <class T> inline void escape(T* p) {
    asm volatile("" : : "g"(p) : "memory");
}

// The yardstick: what YADE's Ig2_Sphere_Sphere_ScGeom does for a pair, inline.
inline bool sphereSphere(const Vector3r& c1, Real r1, const Vector3r& c2, Real r2, ScGeom& g) {
    const Vector3r d = c2 - c1;
    const Real dist2 = d.squaredNorm();
    const Real rs = r1 + r2;
    if (dist2 > rs * rs) return false;
    const Real dist = std::sqrt(dist2);
    g.normal = d / dist;
    g.penetrationDepth = rs - dist;
    g.contactPoint = c1 + (r1 - 0.5 * g.penetrationDepth) * g.normal;
    g.branch1 = g.contactPoint - c1;
    g.branch2 = g.contactPoint - c2;
    return true;
}

double timerOverheadNs;
// Every pair of every row is timed once per round, in this many rounds over the whole benchmark, and
// its fastest time kept: a busy spell of the shared machine (seconds long) then slows one round of a
// row, not the row (timed in one go, a row's median could double).
constexpr int timingRounds = 5;

// ns per call of f over reps calls, timer cost removed.
template <class F> double timeCall(F&& f, int reps) {
    const auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r)
        f();
    const auto t1 = Clock::now();
    return (std::chrono::duration<double, std::nano>(t1 - t0).count() - timerOverheadNs) / reps;
}

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

struct Row {
    std::string algorithm, shapeClass, start;
    double tolerance;
    int pairs;
    double median, p99, depthErr, normalErr;
    int failures;
    long iterationSum = 0; // over the row's pairs (first round)
    int oneIteration = 0;  // pairs with iterations <= 1
};

struct Case {
    Config c;
    Vector3r warm, warmDem;
    double refDepth;
    reference::V3 refNormal;
    bool normalDefined;
};

using Solver = std::function<bool(const Config&, const Vector3r*, const Ig2Params&, ScGeom&)>;

// One row's pairs: timed in every round (ns), errors and failures counted into row in the first.
struct Job {
    Row row; // median and p99 filled from ns at the end
    bool depthErrKnown = true, normalErrKnown = true;
    std::function<double(size_t, bool)> time; // ns per call for pair i; true: count its errors too
    std::vector<double> ns;
    Row result() const {
        Row r = row;
        r.median = percentile(ns, 0.5);
        r.p99 = percentile(ns, 0.99);
        if (!depthErrKnown) r.depthErr = NAN;
        if (!normalErrKnown) r.normalErr = NAN;
        return r;
    }
};

void peJob(std::deque<Job>& jobs, const std::string& alg, const Solver* solve, double tol, ShapeClass cls,
           const std::string& start, const std::vector<Case>* cases, int reps) {
    Job* job = &jobs.emplace_back();
    job->row = {alg, scenario::name(cls), start, tol, static_cast<int>(cases->size()), 0, 0, 0, 0, 0};
    Row* row = &job->row;
    const bool separated = start.rfind("separated", 0) == 0,
               dem = start.size() > 4 && start.substr(start.size() - 4) == "-dem";
    const bool cold = start == "cold", nr = alg == "newton-raphson";
    job->depthErrKnown = !separated || nr;
    job->normalErrKnown = !separated;
    Ig2Params prm;
    prm.tolerance = tol;
    job->time = [=](size_t i, bool account) {
        const Case& k = (*cases)[i];
        const Vector3r* w = cold ? nullptr : dem ? &k.warmDem : &k.warm;
        ScGeom g;
        bool touch = false;
        const double t = timeCall(
            [&] {
                const Config* cp = &k.c;
                escape(cp);
                touch = (*solve)(*cp, w, prm, g);
                escape(&g);
            },
            reps);
        if (!account) return t;
        const double scale = k.c.scale;
        bool bad =
            !g.converged || !std::isfinite(g.penetrationDepth) || !g.normal.allFinite() || touch == separated;
        if (!separated && touch) {
            const double e = std::abs(g.penetrationDepth - k.refDepth) / scale;
            row->depthErr = std::max(row->depthErr, e);
            if (e > 1e-4) bad = true;
            if (k.normalDefined)
                row->normalErr = std::max(row->normalErr, reference::angle(g.normal, k.refNormal));
        }
        if (separated && nr && g.converged)
            row->depthErr = std::max(row->depthErr, std::abs(g.penetrationDepth - k.refDepth) / scale);
        row->failures += bad;
        row->iterationSum += g.iterations;
        row->oneIteration += g.iterations <= 1;
        return t;
    };
}

} // namespace

int main(int argc, char** argv) {
    const std::string csvPath = argc > 1 ? argv[1] : "build/bench/contact.csv";
    const int perClass = argc > 2 ? std::atoi(argv[2]) : 2000;
    {
        std::vector<double> t;
        for (int i = 0; i < 20001; ++i) {
            const auto a = Clock::now();
            const auto b = Clock::now();
            t.push_back(std::chrono::duration<double, std::nano>(b - a).count());
        }
        timerOverheadNs = percentile(t, 0.5);
    }
    const Solver newton = [](const Config& c, const Vector3r* w, const Ig2Params& p, ScGeom& g) {
        return Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(c.s1, c.p1, c.s2, c.p2, w, p, g);
    };
    const Solver nr = [](const Config& c, const Vector3r* w, const Ig2Params& p, ScGeom& g) {
        return contactNewtonRaphson(c.s1, c.p1, c.s2, c.p2, w, p, g);
    };
    std::deque<Job> jobs;

    // Yardstick: sphere pairs overlapping (depth up to 0.5 r) and separated (gap up to 0.1 r), timed in
    // the same rounds as the PE rows.
    struct SP {
        Vector3r c1, c2;
        Real r1, r2;
    };
    std::vector<SP> spheres[2];
    {
        std::mt19937_64 rng(1);
        for (int sep = 0; sep < 2; ++sep) {
            for (int i = 0; i < 20000; ++i) {
                const Real r1 = scenario::logUniform(rng, 0.5, 2), r2 = scenario::logUniform(rng, 0.5, 2);
                const Real rel =
                    sep ? -scenario::logUniform(rng, 1e-9, 0.1) : scenario::logUniform(rng, 1e-9, 0.5);
                const Vector3r c1(scenario::uniform(rng, -1, 1), scenario::uniform(rng, -1, 1),
                                  scenario::uniform(rng, -1, 1));
                spheres[sep].push_back(
                    {c1, c1 + (r1 + r2 - rel * std::min(r1, r2)) * scenario::randomUnit(rng), r1, r2});
            }
            Row* row = &jobs.emplace_back().row;
            *row = {"sphere-sphere",
                    "sphere",
                    sep ? "separated" : "contact",
                    0,
                    static_cast<int>(spheres[sep].size()),
                    0,
                    0,
                    0,
                    0,
                    0};
            const std::vector<SP>* sp = &spheres[sep];
            jobs.back().time = [row, sp, sep](size_t i, bool account) {
                ScGeom g;
                bool touch = false;
                const double t = timeCall(
                    [&] {
                        const SP* p = &(*sp)[i];
                        escape(p);
                        touch = sphereSphere(p->c1, p->r1, p->c2, p->r2, g);
                        escape(&g);
                    },
                    256);
                if (account) row->failures += touch == static_cast<bool>(sep);
                return t;
            };
        }
    }

    const double tolerances[] = {1e-6, 1e-9, 1e-12};
    const auto tStart = Clock::now();
    std::vector<Case> over[scenario::numShapeClasses], sep[scenario::numShapeClasses];
    for (int ci = 0; ci < scenario::numShapeClasses; ++ci) {
        const ShapeClass cls = static_cast<ShapeClass>(ci);
        std::mt19937_64 rng(1000 + ci),
            rngDem(5000 + ci); // (the dem turns leave the other rows' pairs as they were)
        for (int i = 0; i < perClass; ++i) {
            Case k{scenario::make(cls, scenario::logUniform(rng, 1e-9, 0.5), rng), {}, {}, 0, {}, true};
            const auto ref = reference::signedDistance(k.c.s1, k.c.p1, k.c.s2, k.c.p2, {k.c.normal}, 3000, 8);
            k.refDepth = static_cast<double>(ref.best.g);
            k.refNormal = ref.best.n;
            k.normalDefined = ref.second.g - ref.best.g >= 1e-8 * k.c.scale;
            k.warm = scenario::perturb(ref.best.n.cast<Real>(), scenario::logUniform(rng, 1e-6, 1e-2), rng);
            k.warmDem = scenario::perturb(ref.best.n.cast<Real>(), scenario::demTurn(rngDem), rngDem);
            over[ci].push_back(k);
            Case s{scenario::make(cls, -scenario::logUniform(rng, 1e-9, 1e-1), rng), {}, {}, 0, {}, true};
            s.refDepth = s.c.delta;
            s.refNormal = s.c.normal.cast<reference::LD>();
            s.warm = scenario::perturb(s.c.normal, scenario::logUniform(rng, 1e-6, 1e-2), rng);
            s.warmDem = scenario::perturb(s.c.normal, scenario::demTurn(rngDem), rngDem);
            sep[ci].push_back(s);
        }
        for (double tol : tolerances) {
            for (const auto& [name, solver] :
                 {std::pair<std::string, const Solver*>{"newton", &newton},
                  std::pair<std::string, const Solver*>{"newton-raphson", &nr}}) {
                peJob(jobs, name, solver, tol, cls, "warm", &over[ci], 16);
                peJob(jobs, name, solver, tol, cls, "cold", &over[ci], 8);
                peJob(jobs, name, solver, tol, cls, "separated", &sep[ci], 16);
            }
            peJob(jobs, "newton", &newton, tol, cls, "warm-dem", &over[ci], 16);
            peJob(jobs, "newton", &newton, tol, cls, "separated-dem", &sep[ci], 16);
        }
    }
    std::fprintf(stderr, "pairs and references made (%.0f s)\n",
                 std::chrono::duration<double>(Clock::now() - tStart).count());
    for (auto& j : jobs)
        j.ns.assign(j.row.pairs, INFINITY);
    for (int round = 0; round < timingRounds; ++round) {
        for (auto& j : jobs)
            for (size_t i = 0; i < j.ns.size(); ++i)
                j.ns[i] = std::min(j.ns[i], j.time(i, round == 0));
        std::fprintf(stderr, "timing round %d of %d done (%.0f s)\n", round + 1, timingRounds,
                     std::chrono::duration<double>(Clock::now() - tStart).count());
    }
    std::vector<Row> rows;
    for (const auto& j : jobs)
        rows.push_back(j.result());

    // Stress: 1e6 configurations, cold and warm, default tolerance, failures only.
    long stressFail[2] = {0, 0};
    const long stressN = 1000000;
    {
        std::mt19937_64 rng(4242);
        for (long i = 0; i < stressN; ++i) {
            const ShapeClass cls = static_cast<ShapeClass>(i % scenario::numShapeClasses);
            const Config c = scenario::make(cls, scenario::randomDelta(rng), rng);
            const Vector3r warm = scenario::perturb(c.normal, scenario::logUniform(rng, 1e-6, 1e-1), rng);
            for (int s = 0; s < 2; ++s) {
                ScGeom g;
                const bool touch = newton(c, s ? &warm : nullptr, Ig2Params{}, g);
                const bool ok = g.converged && std::isfinite(g.penetrationDepth) && g.normal.allFinite() &&
                                touch == (c.delta > 0) &&
                                (!touch || (g.penetrationDepth <= c.delta + 1e-10 * c.scale &&
                                            g.contactPoint.allFinite())) &&
                                (touch || g.penetrationDepth <= 0);
                stressFail[s] += !ok;
            }
        }
        for (int s = 0; s < 2; ++s)
            rows.push_back({"newton", "all-classes-stress", s ? "warm" : "cold", 1e-12,
                            static_cast<int>(stressN), NAN, NAN, NAN, NAN, static_cast<int>(stressFail[s])});
    }

    std::filesystem::path out(csvPath);
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    std::ofstream csv(csvPath);
    csv << "algorithm,tolerance,shape_class,start,pairs,median_ns,p99_ns,max_depth_err,max_normal_err_rad,"
           "failures,"
           "mean_iterations,one_iteration_pct\n";
    std::printf("%-15s %-8s %-19s %-13s %8s %10s %10s %10s %10s %8s %6s %6s\n", "algorithm", "tol",
                "shape_class", "start", "pairs", "median_ns", "p99_ns", "depth_err", "normal_err", "failures",
                "its", "its<=1");
    for (const auto& r : rows) {
        // (the sphere and stress rows have no iterations)
        const bool its = r.algorithm != "sphere-sphere" && r.shapeClass != "all-classes-stress";
        const double meanIts = its ? static_cast<double>(r.iterationSum) / r.pairs : NAN;
        const double onePct = its ? 100.0 * r.oneIteration / r.pairs : NAN;
        char line[512];
        std::snprintf(line, sizeof line, "%s,%g,%s,%s,%d,%.1f,%.1f,%.3g,%.3g,%d,%.2f,%.1f",
                      r.algorithm.c_str(), r.tolerance, r.shapeClass.c_str(), r.start.c_str(), r.pairs,
                      r.median, r.p99, r.depthErr, r.normalErr, r.failures, meanIts, onePct);
        csv << line << "\n";
        std::printf("%-15s %-8g %-19s %-13s %8d %10.1f %10.1f %10.2e %10.2e %8d %6.2f %6.1f\n",
                    r.algorithm.c_str(), r.tolerance, r.shapeClass.c_str(), r.start.c_str(), r.pairs,
                    r.median, r.p99, r.depthErr, r.normalErr, r.failures, meanIts, onePct);
    }

    const double sphereContact = rows[0].median, sphereSep = rows[1].median;
    std::printf("\nRatios to sphere-sphere (contact %.1f ns, separated %.1f ns), newton at tol 1e-12; "
                "targets: warm <= 20, "
                "cold <= 100, separated <= 5\n",
                sphereContact, sphereSep);
    std::printf("%-14s %8s %8s %16s %16s %9s %14s\n", "shape_class", "warm", "cold", "sep/sph-contact",
                "sep/sph-separated", "warm-dem", "sep-dem/contact");
    for (const auto& r : rows) {
        if (r.algorithm != "newton" || r.tolerance != 1e-12 || r.start != "warm" ||
            r.shapeClass == "all-classes-stress")
            continue;
        double cold = NAN, sep = NAN, warmDem = NAN, sepDem = NAN;
        for (const auto& q : rows)
            if (q.algorithm == "newton" && q.tolerance == 1e-12 && q.shapeClass == r.shapeClass) {
                if (q.start == "cold") cold = q.median;
                if (q.start == "separated") sep = q.median;
                if (q.start == "warm-dem") warmDem = q.median;
                if (q.start == "separated-dem") sepDem = q.median;
            }
        std::printf("%-14s %8.1f %8.1f %16.1f %16.1f %9.1f %14.1f\n", r.shapeClass.c_str(),
                    r.median / sphereContact, cold / sphereContact, sep / sphereContact, sep / sphereSep,
                    warmDem / sphereContact, sepDem / sphereContact);
    }
    std::printf("\nStress (1e6 configurations, tol 1e-12): failures cold %ld, warm %ld\nCSV: %s\n",
                stressFail[0], stressFail[1], csvPath.c_str());
    return stressFail[0] + stressFail[1] > 0 ? 1 : 0;
}
