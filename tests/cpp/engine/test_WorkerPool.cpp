#include "engine/WorkerPool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

#include <pthread.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

using namespace pe;

TEST(WorkerPool, EveryItemOnceOnAnyThreadCountAndTheCallerSeesTheWrites) {
    for (int threads = 1; threads <= 4; ++threads) {
        WorkerPool pool(threads);
        ASSERT_EQ(pool.size(), threads);
        std::vector<int> x(10007, 0);
        for (int round = 1; round <= 300; ++round) {
            pool.forChunks(int(x.size()), 64, [&](int lo, int hi, int t) {
                ASSERT_TRUE(t >= 0 && t < threads);
                for (int i = lo; i < hi; ++i)
                    x[i] += 1;
            });
            for (int i = 0; i < int(x.size()); ++i)
                ASSERT_EQ(x[i], round) << "item " << i << ", round " << round;
        }
    }
}

TEST(WorkerPool, WorkersTakePart) {
    // The caller is slow at every chunk: a worker must take a share, or the test runs 400 ms.
    WorkerPool pool(2);
    long byThread[2] = {0, 0};
    pool.forChunks(400, 1, [&](int lo, int hi, int t) {
        if (t == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        byThread[t] += hi - lo;
    });
    EXPECT_EQ(byThread[0] + byThread[1], 400);
    EXPECT_GT(byThread[1], 200);
}

TEST(WorkerPool, SleepingWorkersWakeForTheNextJob) {
    // Workers that stopped spinning (1e-4 s) must still take part: the caller is slow, so a worker
    // that was not woken would leave it every chunk.
    WorkerPool pool(2, 1e-4);
    long byWorker = 0;
    for (int j = 0; j < 60; ++j) {
        std::this_thread::sleep_for(std::chrono::microseconds(j % 2 ? 2000 : 300));
        pool.forChunks(40, 1, [&](int, int, int t) {
            if (t == 0)
                std::this_thread::sleep_for(std::chrono::microseconds(200));
            else
                ++byWorker;
        });
    }
    EXPECT_GT(byWorker, 60 * 10);
}

TEST(WorkerPool, BlocksPartitionTheRangeInOrderAsEvenlyAsPossible) {
    for (int n = 0; n <= 70; ++n) {
        for (int T = 1; T <= 6; ++T) {
            int next = 0, least = n, most = 0;
            for (int t = 0; t < T; ++t) {
                const std::pair<int, int> b = WorkerPool::block(n, t, T);
                ASSERT_EQ(b.first, next) << "n " << n << " T " << T << " t " << t;
                ASSERT_LE(b.first, b.second);
                least = std::min(least, b.second - b.first);
                most = std::max(most, b.second - b.first);
                next = b.second;
            }
            EXPECT_EQ(next, n);
            EXPECT_LE(most - least, 1) << "n " << n << " T " << T;
        }
    }
}

namespace {
using namespace std::chrono_literals;

// CPU time a thread has used [s].
double cpuSeconds(clockid_t thread) {
    timespec ts{};
    clock_gettime(thread, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// A job of 40 items on a 2-thread pool, slow on the caller (5 ms a chunk) so that the worker takes
// some; every item must run once. True when the worker took part; `worker` is then its CPU clock.
// The caller's own time is long enough that a worker taken off its core for a moment does not cost
// more than half of it (which would send the worker to rest).
bool jobTheWorkerJoins(WorkerPool& pool, clockid_t& worker) {
    std::vector<int> runs(40, 0);
    bool joined = false;
    clockid_t clock{};
    pool.forChunks(40, 1, [&](int lo, int hi, int t) {
        if (t == 0)
            std::this_thread::sleep_for(5ms);
        else if (!joined)
            joined = pthread_getcpuclockid(pthread_self(), &clock) == 0;
        for (int i = lo; i < hi; ++i)
            ++runs[i];
    });
    for (int i = 0; i < 40; ++i)
        EXPECT_EQ(runs[i], 1) << "item " << i;
    if (joined) worker = clock;
    return joined;
}

// A polling worker uses CPU time: most of a core on an idle machine, and still some 30 us in every
// 50 ms on one whose cores are taken (it yields at every turn). A sleeping one uses none at all.
bool polls(clockid_t thread) {
    const double c0 = cpuSeconds(thread);
    for (const auto end = std::chrono::steady_clock::now() + 1s; std::chrono::steady_clock::now() < end;) {
        if (cpuSeconds(thread) - c0 >= 10e-6) return true;
        std::this_thread::sleep_for(1ms);
    }
    return false;
}

// Whether the thread is seen using no CPU time over 50 ms within the next two seconds.
bool fallsAsleep(clockid_t thread) {
    for (const auto end = std::chrono::steady_clock::now() + 2s; std::chrono::steady_clock::now() < end;) {
        const double c0 = cpuSeconds(thread);
        std::this_thread::sleep_for(50ms);
        if (cpuSeconds(thread) - c0 < 1e-6) return true;
    }
    return false;
}

// Destroys the pool on a thread of its own: true when the destructor returned within `bound`. If it
// did not, the pool and that thread are abandoned, so that the test fails instead of hanging.
bool closesWithin(std::unique_ptr<WorkerPool> pool, std::chrono::milliseconds bound) {
    auto returned = std::make_shared<std::promise<void>>();
    std::future<void> done = returned->get_future();
    std::thread([p = pool.release(), returned] {
        delete p;
        returned->set_value();
    }).detach();
    return done.wait_for(bound) == std::future_status::ready;
}
} // namespace

TEST(WorkerPool, ClosesWhetherItsWorkersSpinOrSleep) {
    // Polling: the worker would poll for 10 s after a job; the destructor must stop it now, not
    // when that spell is over. A job after a costly wait for the worker (a loaded machine) leaves it
    // resting instead, so jobs run until the worker is seen polling.
    auto spinning = std::make_unique<WorkerPool>(2, 10.0);
    clockid_t worker{};
    ASSERT_TRUE(jobTheWorkerJoins(*spinning, worker)) << "the worker never took part";
    bool polling = polls(worker);
    for (int job = 0; job < 8 && !polling; ++job) {
        jobTheWorkerJoins(*spinning, worker);
        polling = polls(worker);
    }
    ASSERT_TRUE(polling) << "the worker was never seen polling between jobs";
    // 2 s: far short of the 10 s spell, far beyond a join.
    EXPECT_TRUE(closesWithin(std::move(spinning), 2s)) << "the destructor waited for a polling worker";

    // Asleep: the worker stops polling 1e-4 s after a job; the destructor must wake it to join it.
    auto sleeping = std::make_unique<WorkerPool>(2, 1e-4);
    ASSERT_TRUE(jobTheWorkerJoins(*sleeping, worker)) << "the worker never took part";
    ASSERT_TRUE(fallsAsleep(worker)) << "the worker never went to sleep";
    EXPECT_TRUE(closesWithin(std::move(sleeping), 2s)) << "the destructor never woke a sleeping worker";
}

TEST(WorkerPool, RefusesFewerThanOneThread) {
    EXPECT_THROW(WorkerPool(0), std::invalid_argument);
    EXPECT_THROW(WorkerPool(-2), std::invalid_argument);
}

TEST(WorkerPool, ChunksCoverEveryItemOnceAndAFastThreadTakesASlowOnesShare) {
    WorkerPool pool(2);
    for (int n : {0, 1, 63, 64, 65, 1000, 4097}) {
        std::vector<int> seen(n, 0);
        std::vector<long> byThread(2, 0);
        pool.forChunks(n, 64, [&](int lo, int hi, int t) {
            // Thread 1 is held up at its first chunk: thread 0 must finish the rest.
            if (t == 1 && byThread[1] == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
            for (int i = lo; i < hi; ++i)
                ++seen[i];
            byThread[t] += hi - lo;
        });
        for (int i = 0; i < n; ++i)
            ASSERT_EQ(seen[i], 1) << "item " << i << " of " << n;
        EXPECT_EQ(byThread[0] + byThread[1], n);
        if (n >= 1000) {
            EXPECT_LE(byThread[1], 64) << n << " items: the held-up thread should have done one chunk";
        }
    }
}

TEST(WorkerPool, KnowsWhenItWasMadeInAnotherProcess) {
    WorkerPool pool(2);
    EXPECT_TRUE(pool.inThisProcess());
    const pid_t child = fork();
    if (child == 0) _exit(pool.inThisProcess() ? 1 : 0); // the child: no workers of its own
    int status = -1;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "the forked child took the pool for its own";
}

namespace {
// A job in which the worker, once in, is held up 50 ms inside its first chunk (the caller is slow
// enough that the worker gets in): the caller waits for it. True when the worker took part.
bool jobWithAHeldUpWorker(WorkerPool& pool) {
    std::atomic<bool> holdUp{true};
    pool.forChunks(100, 1, [&](int, int, int t) {
        if (t == 0)
            std::this_thread::sleep_for(std::chrono::microseconds(100));
        else if (holdUp.exchange(false))
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
    });
    return !holdUp.load();
}
// A job slow on the caller (200 chunks of 100 us): the items the worker did, 0 if it was not asked.
long workerShare(WorkerPool& pool) {
    std::atomic<long> byWorker{0};
    pool.forChunks(200, 1, [&](int, int, int t) {
        if (t == 0)
            std::this_thread::sleep_for(std::chrono::microseconds(100));
        else
            ++byWorker;
    });
    return byWorker.load();
}
} // namespace

TEST(WorkerPool, AfterALongWaitForAWorkerTheCallerGoesOnAlone) {
    // The worker is held up 50 ms inside a chunk: the caller waits, and then runs the next job
    // alone instead of waiting again; with no more waits, the worker is back in the one after.
    WorkerPool pool(2);
    ASSERT_TRUE(jobWithAHeldUpWorker(pool)) << "the worker never took part";
    EXPECT_EQ(workerShare(pool), 0) << "the job after a long wait runs on the caller alone";
    EXPECT_GT(workerShare(pool), 0) << "the worker is asked again";
}

TEST(WorkerPool, ALongWaitSoonAfterAnotherDoublesTheCallersTurnAlone) {
    // A held-up worker, one shared job that goes well, and the worker held up again: the second
    // costly wait came within 64 jobs of the first, so the caller now goes on alone for two jobs,
    // not one (a loaded machine keeps taking the worker's core; retrying after every good job
    // made 2 threads slower than one there).
    WorkerPool pool(2);
    ASSERT_TRUE(jobWithAHeldUpWorker(pool)) << "the worker never took part";
    EXPECT_EQ(workerShare(pool), 0) << "the job after a long wait runs on the caller alone";
    ASSERT_GT(workerShare(pool), 0) << "the worker is asked again after one job alone";
    ASSERT_TRUE(jobWithAHeldUpWorker(pool)) << "the worker never took part";
    EXPECT_EQ(workerShare(pool), 0) << "first of two jobs alone";
    EXPECT_EQ(workerShare(pool), 0) << "second of two jobs alone";
    EXPECT_GT(workerShare(pool), 0) << "the worker is asked again, woken from its rest";
}
