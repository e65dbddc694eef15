#include "engine/WorkerPool.hpp"

#include "engine/WallClock.hpp"

#include <sched.h>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace pe {

WorkerPool::WorkerPool(int threads, double spinSeconds) : spinSeconds_(spinSeconds), pid_(getpid()) {
    if (threads < 1)
        throw std::invalid_argument("WorkerPool: threads = " + std::to_string(threads) + " must be >= 1");
    cursor_.reset(new Cursor[threads]);
    workers_.reserve(threads - 1);
    for (int t = 1; t < threads; ++t)
        workers_.emplace_back([this, t] { work(t); });
}

WorkerPool::~WorkerPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& w : workers_)
        w.join();
}

bool WorkerPool::inThisProcess() const {
    return getpid() == pid_;
}

void WorkerPool::takeChunks(int t) {
    const int T = size();
    for (int k = 0; k < T; ++k) {
        Cursor& c = cursor_[(t + k) % T];
        for (;;) {
            const int lo = c.next.fetch_add(chunk_, std::memory_order_relaxed);
            if (lo >= c.end) break;
            call_(f_, lo, std::min(lo + chunk_, c.end), t);
        }
    }
}

void WorkerPool::dispatch(Call call, void* f) {
    call_ = call;
    f_ = f;
    if (skip_ > 0) {
        --skip_;
        takeChunks(0);
        return;
    }
    const auto t0 = WallClock::now();
    rest_.store(false);
    open_.store(true);
    // Sequentially consistent throughout: a worker that counted itself a sleeper before this
    // increment is woken below; one that counts itself later sees the new generation first.
    generation_.fetch_add(1);
    if (sleepers_.load() > 0) {
        { std::lock_guard<std::mutex> lock(mutex_); }
        wake_.notify_all();
    }
    takeChunks(0);
    // Every chunk is taken. Close the job: a worker that enters after this sees it closed and leaves
    // without touching it; one that entered before is waited for (it may be inside a chunk).
    open_.store(false);
    const auto t1 = WallClock::now();
    while (inside_.load() > 0)
        sched_yield();
    // A worker the machine took off its core in the middle of a chunk holds the caller until it
    // is back (a time slice). When that cost more than half the caller's own work, the next jobs
    // run on the caller alone, for twice as many jobs each time it happens again before 64 jobs
    // went well, and the workers sleep until then.
    const double own = seconds(t0, t1), waited = seconds(t1, WallClock::now());
    if (waited > 0.5 * own && waited > 20e-6) {
        skip_ = backoff_;
        backoff_ = std::min(2 * backoff_, 256);
        calm_ = 0;
        rest_.store(true);
    } else if (++calm_ >= 64) {
        backoff_ = std::max(1, backoff_ / 2);
        calm_ = 0;
    }
}

void WorkerPool::work(int t) {
    unsigned long seen = 0;
    for (;;) {
        const auto idleSince = WallClock::now();
        unsigned long g;
        for (;;) {
            g = generation_.load();
            if (g != seen || stop_.load()) break;
            // Yield, not a bare spin: on a loaded machine the core goes to whoever can use it.
            sched_yield();
            if (rest_.load() || seconds(idleSince, WallClock::now()) > spinSeconds_) {
                std::unique_lock<std::mutex> lock(mutex_);
                sleepers_.fetch_add(1);
                wake_.wait(lock, [&] { return generation_.load() != seen || stop_.load(); });
                sleepers_.fetch_sub(1);
            }
        }
        if (stop_.load()) return;
        seen = g;
        inside_.fetch_add(1);
        // Still the job of generation g, and still open: then the caller waits for us. (A job
        // closed, or already followed by another, is none of ours: the next turn sees the new one.)
        if (open_.load() && generation_.load() == g) takeChunks(t);
        inside_.fetch_sub(1);
    }
}

} // namespace pe
