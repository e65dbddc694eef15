// Benchmark of pe::BroadPhase: microseconds per body and update on a dense, packing-like set of
// boxes (jittered cubic lattice of spacing 1, boxes 1.05 +- 15 % wide, so each body overlaps its
// neighbours as in a packing), in open space and in an orthogonal periodic cell, for
//   rebuild: the margin is used up every step (forced with invalidate()), the full grid build;
//   check:   bodies moved less than the margin, only the containment test runs.
// Also counts heap allocations inside the timed loops (must be 0 once warmed up), and times the
// rebuild on 2 threads (a WorkerPool) against 1 in wall time, alternating, as the speed-up of the
// fastest repetitions.
// Usage: bench_broadphase [csv path, default bench_broadphase.csv]
#include "AllocationCounter.hpp"
#include "engine/BroadPhase.hpp"
#include "engine/WorkerPool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <new>
#include <random>
#include <vector>

using namespace pe;

namespace {

struct Scene {
    std::vector<Aabb> boxes, moved; // moved: every body displaced by less than the margin
    Matrix3r cell;                  // the lattice's periodic cell [length]
};

Scene packing(int n, Real margin, std::mt19937_64& rng) {
    const int side = int(std::ceil(std::cbrt(double(n))));
    std::uniform_real_distribution<double> u(-1, 1);
    Scene s;
    s.cell = Matrix3r::Identity() * side;
    for (int i = 0; i < n; ++i) {
        const Vector3r c(i % side + 0.5 + 0.1 * u(rng), (i / side) % side + 0.5 + 0.1 * u(rng),
                         i / (side * side) + 0.5 + 0.1 * u(rng));
        const Vector3r half = 0.525 * Vector3r(1 + 0.15 * u(rng), 1 + 0.15 * u(rng), 1 + 0.15 * u(rng));
        s.boxes.push_back({c - half, c + half});
        const Vector3r d = 0.4 * margin * Vector3r(u(rng), u(rng), u(rng));
        s.moved.push_back({c - half + d, c + half + d});
    }
    return s;
}

struct Timing {
    double usPerBody;
    long allocs;
};

// This thread's CPU time [us]: on a shared machine it leaves out the time other processes ran.
double cpuMicroseconds() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

// Fastest of the repetitions (the least disturbed) of one update, per body.
template <class F> Timing time(int n, int reps, F&& f) {
    std::vector<double> t;
    t.reserve(reps);
    f(); // warm-up: buffers reach their size
    const long a0 = allocations;
    for (int r = 0; r < reps; ++r) {
        const double t0 = cpuMicroseconds();
        f();
        t.push_back(cpuMicroseconds() - t0);
    }
    const long a = allocations - a0;
    return {*std::min_element(t.begin(), t.end()) / n, a};
}

// Wall time [us]: threads working together are timed as a whole.
double wallMicroseconds() {
    return 1e-3 * double(std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::steady_clock::now().time_since_epoch())
                             .count());
}

// Speed-up of a rebuild on 2 threads over 1 (fastest wall times, the runs alternating).
double rebuildSpeedup(const std::vector<Aabb>& boxes, const PeriodicCell* cell, Real margin, int reps) {
    WorkerPool pool(2);
    BroadPhase one(BroadPhase::Params{margin}), two(BroadPhase::Params{margin});
    one.setPeriodic(cell);
    two.setPeriodic(cell);
    two.setPool(&pool);
    double best1 = 1e300, best2 = 1e300;
    for (int r = 0; r <= reps; ++r) {
        for (BroadPhase* bp : {&one, &two}) {
            bp->invalidate();
            const double t0 = wallMicroseconds();
            bp->update(boxes);
            const double t = wallMicroseconds() - t0;
            double& best = bp == &one ? best1 : best2;
            if (r > 0) best = std::min(best, t); // r = 0: warm-up
        }
    }
    return best1 / best2;
}

} // namespace

int main(int argc, char** argv) {
    const char* csvPath = argc > 1 ? argv[1] : "bench_broadphase.csv";
    FILE* csv = std::fopen(csvPath, "w");
    if (!csv) {
        std::perror(csvPath);
        return 1;
    }
    std::fprintf(csv, "N,space,verletDist,us_per_body_rebuild,us_per_body_check,pairs_per_body,allocs,"
                      "rebuild_speedup_2_threads\n");
    std::printf("%8s %-9s %10s %16s %14s %12s %7s %17s\n", "N", "space", "verletDist", "rebuild[us/body]",
                "check[us/body]", "pairs/body", "allocs", "rebuild 2 threads");
    const Real margin = 0.05; // [length], 5 % of the body size
    std::mt19937_64 rng(42);
    for (const int n : {1000, 4000, 16000, 100000}) {
        const Scene s = packing(n, margin, rng);
        const PeriodicCell cell(s.cell);
        for (const bool periodic : {false, true}) {
            BroadPhase bp(BroadPhase::Params{margin});
            if (periodic) bp.setPeriodic(&cell);
            const int reps = std::max(5, 3000000 / n / 50);
            const Timing rebuild = time(n, reps, [&] {
                bp.invalidate();
                bp.update(s.boxes);
            });
            const double pairsPerBody = double(bp.pairs().size()) / n;
            bool flip = false;
            const long rebuildsBefore = bp.stats().rebuilds;
            const Timing check = time(n, reps * 20, [&] { bp.update((flip = !flip) ? s.moved : s.boxes); });
            if (bp.stats().rebuilds != rebuildsBefore) {
                std::fprintf(stderr, "check loop rebuilt: the motion exceeds the margin\n");
                return 1;
            }
            const double speedup = rebuildSpeedup(s.boxes, periodic ? &cell : nullptr, margin, reps);
            const char* space = periodic ? "periodic" : "open";
            std::printf("%8d %-9s %10.3g %16.3f %14.4f %12.2f %7ld %16.2fx\n", n, space, margin,
                        rebuild.usPerBody, check.usPerBody, pairsPerBody, rebuild.allocs + check.allocs,
                        speedup);
            std::fprintf(csv, "%d,%s,%g,%.5f,%.6f,%.3f,%ld,%.3f\n", n, space, margin, rebuild.usPerBody,
                         check.usPerBody, pairsPerBody, rebuild.allocs + check.allocs, speedup);
        }
    }
    std::fclose(csv);
    std::printf("raw numbers: %s\n", csvPath);
    return 0;
}
