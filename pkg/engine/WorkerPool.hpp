#pragma once
// WorkerPool: the engine's own worker threads for its parallel loops.
//
// Why not OpenMP's team: libgomp decides how its idle threads wait once per process, when it is
// loaded (OMP_WAIT_POLICY, GOMP_SPINCOUNT), and YADE loads it before us; and an OpenMP loop waits
// for every thread of the team. Both failed the engine on this project's 2-core VMs, measured
// inside YADE's loop at N = 4000:
//   - sleeping workers (passive): 2 threads no faster than one (0.94x). Each thread's CPU time per
//     pair rose from 85 ns to 150-250 ns: a virtual CPU that halts between steps comes back slow.
//   - spinning workers (active, or the default spin count): 1.6-1.7x on an idle machine, but on a
//     loaded one 20x slower than one thread: every loop waited for a descheduled thread.
// These workers wait for the next job spinning, but yield the core at every turn to any other
// runnable thread, and sleep after spinSeconds without a job. And a worker is help, never a
// dependency: the calling thread takes chunks of the range until none is left, a worker joins in
// when it gets a core, and the caller waits only for chunks a worker has already begun. When such
// a wait costs more than half the job (a loaded machine took the worker's core), the next jobs run
// on the caller alone, and the workers sleep meanwhile (a polling worker would share the caller's
// core: three runnable threads on two cores): 1, 2, 4 ... up to 256 jobs, doubling at each costly
// wait and halving after 64 shared jobs without one. (Going back to 1 after any good job, the pool
// retried so often on a loaded 2-core machine that 2 threads ran at 0.67-0.86x one thread; with
// the memory and the sleep, at 0.95-0.97x, and unchanged on an idle machine.)
//
// forChunks(n, chunk, f) covers [0, n) with calls f(lo, hi, t), t the thread (0 = the caller):
// each thread starts on its own contiguous block (so on an idle machine thread t gets block t, in
// its cache from the last step) and then takes chunks left in the others' blocks. Who runs an item
// must not change its result, and f must not throw (record and rethrow after).
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace pe {

class WorkerPool {
  public:
    // threads >= 1 (1: no worker, the caller does everything). spinSeconds: how long an idle
    // worker polls before it sleeps [s]; longer than the host's serial work between two steps
    // keeps the workers' cores warm.
    explicit WorkerPool(int threads, double spinSeconds = 0.05);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    int size() const { return int(workers_.size()) + 1; }
    // False in a child forked after the pool was made: the child has none of its workers, so the
    // pool can neither run a job nor be destroyed there (joining them is undefined).
    bool inThisProcess() const;

    template <class F> void forChunks(int n, int chunk, F&& f) {
        const int T = size();
        for (int t = 0; t < T; ++t) {
            const std::pair<int, int> b = block(n, t, T);
            cursor_[t].next.store(b.first, std::memory_order_relaxed);
            cursor_[t].end = b.second;
        }
        chunk_ = std::max(1, chunk);
        using G = std::remove_reference_t<F>;
        dispatch([](void* g, int lo, int hi, int t) { (*static_cast<G*>(g))(lo, hi, t); }, &f);
    }

    // The t-th of T contiguous blocks of [0, n), sizes differing by at most one (OpenMP's
    // schedule(static) without a chunk size).
    static std::pair<int, int> block(int n, int t, int T) {
        const long long q = n / T, r = n % T;
        const long long lo = t * q + std::min<long long>(t, r);
        return {int(lo), int(lo + q + (t < r ? 1 : 0))};
    }

  private:
    using Call = void (*)(void*, int, int, int);
    void dispatch(Call call, void* f);
    void takeChunks(int t);
    void work(int t);

    struct alignas(64) Cursor {
        std::atomic<int> next{0}; // first item of the block not yet taken
        int end = 0;
    };
    std::vector<std::thread> workers_;
    std::unique_ptr<Cursor[]> cursor_; // one per thread
    const double spinSeconds_;
    const long pid_;
    Call call_ = nullptr;
    void* f_ = nullptr;
    int chunk_ = 1;
    int skip_ = 0;    // jobs still to run on the caller alone
    int backoff_ = 1; // how many the next costly wait for a worker makes it
    int calm_ = 0;    // jobs shared without a costly wait since the last one (or the last halving)
    std::atomic<unsigned long> generation_{0}; // one more per job; workers look at a job when it changes
    std::atomic<bool> open_{false};            // the current job still takes workers in
    std::atomic<int> inside_{0};               // workers in the current job (or checking whether to enter)
    std::atomic<int> sleepers_{0};             // workers asleep on wake_ (or about to be)
    std::atomic<bool> stop_{false};
    std::atomic<bool> rest_{false}; // the caller runs the next jobs alone: sleep, do not poll
    std::mutex mutex_;
    std::condition_variable wake_;
};

} // namespace pe
