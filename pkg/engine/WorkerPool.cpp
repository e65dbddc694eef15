#include "engine/WorkerPool.hpp"

#include "engine/WallClock.hpp"

#include <sched.h>
#include <unistd.h>
#include <stdexcept>
#include <string>

namespace pe {

WorkerPool::WorkerPool(int threads, double spinSeconds) : spinSeconds_(spinSeconds), pid_(getpid()) {
    if (threads < 1) throw std::invalid_argument("WorkerPool: threads = " + std::to_string(threads) + " must be >= 1");
    cursor_.reset(new Cursor[threads]);
    workers_.reserve(threads - 1);
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

WorkerPool::~WorkerPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& w : workers_) w.join();
}

bool WorkerPool::inThisProcess() const { return getpid() == pid_; }

void WorkerPool::dispatch(Call call, void* job) {
    call_ = call;
    job_ = job;
    pending_.store(int(workers_.size()));
    // Sequentially consistent: a worker that counted itself a sleeper before this increment is
    // woken below; one that counts itself later sees the new generation before it sleeps.
    generation_.fetch_add(1);
    if (sleepers_.load() > 0) {
        { std::lock_guard<std::mutex> lock(mutex_); }
        wake_.notify_all();
    }
    call(job, 0);
    while (pending_.load(std::memory_order_acquire) > 0) sched_yield();
}

void WorkerPool::work(int t) {
    unsigned long seen = 0;
    for (;;) {
        const auto idleSince = WallClock::now();
        unsigned long g;
        for (;;) {
            g = generation_.load(std::memory_order_acquire);
            if (g != seen || stop_.load()) break;
            // Yield, not a bare spin: on a loaded machine the core goes to whoever can use it.
            sched_yield();
            if (seconds(idleSince, WallClock::now()) > spinSeconds_) {
                std::unique_lock<std::mutex> lock(mutex_);
                sleepers_.fetch_add(1);
                wake_.wait(lock, [&] { return generation_.load() != seen || stop_.load(); });
                sleepers_.fetch_sub(1);
            }
        }
        if (stop_.load()) return;
        seen = g;
        call_(job_, t);
        pending_.fetch_sub(1, std::memory_order_release);
    }
}

} // namespace pe
