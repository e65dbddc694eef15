#pragma once
// EngineThreads: the engine's worker pool, made for the thread count a step asks for, and how the
// engine's phases share out their loops on it. A loop runs on the calling thread alone when there
// is no pool or it is too short to pay for the workers; each thread's counts of a loop sit on a
// cache line of their own, so no line is written by two threads.
#include "engine/WorkerPool.hpp"

#include <memory>
#include <vector>

namespace pe {

// f(lo, hi, t) over chunks of [0, n) on the pool's threads (WorkerPool::forChunks); on the calling
// thread alone when pool is nullptr or there are fewer than `least` items.
template <class F> void forChunks(WorkerPool* pool, int n, int least, F&& f) {
    if (!pool || n < least)
        f(0, n, 0);
    else
        pool->forChunks(n, 64, f);
}

// One thread's counts in a loop.
struct alignas(64) ThreadCounts {
    long count = 0, contacts = 0, created = 0, asleep = 0;
};

// counts zeroed, one entry per thread of pool (which, once the vector has grown to the pool's size,
// allocates nothing).
inline void clearCounts(std::vector<ThreadCounts>& counts, const WorkerPool* pool) {
    counts.assign(pool ? pool->size() : 1, ThreadCounts{});
}

class EngineThreads {
  public:
    // The pool for a step on `threads` threads (0 = OpenMP's default); nullptr for one thread.
    WorkerPool* forStep(int threads);
    WorkerPool* pool() const { return pool_.get(); }

  private:
    std::unique_ptr<WorkerPool> pool_; // threads > 1 only
};

} // namespace pe
