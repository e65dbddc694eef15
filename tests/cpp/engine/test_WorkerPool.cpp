#include "engine/WorkerPool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

#include <sys/wait.h>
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
                for (int i = lo; i < hi; ++i) x[i] += 1;
            });
            for (int i = 0; i < int(x.size()); ++i) ASSERT_EQ(x[i], round) << "item " << i << ", round " << round;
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
            if (t == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
            else ++byWorker;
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

TEST(WorkerPool, ClosesWhetherItsWorkersSpinOrSleep) {
    {
        WorkerPool spinning(2, 10.0);
        spinning.forChunks(10, 1, [](int, int, int) {});
    }  // joined while spinning: must not wait the 10 s out
    WorkerPool sleeping(2, 1e-4);
    sleeping.forChunks(10, 1, [](int, int, int) {});
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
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
            for (int i = lo; i < hi; ++i) ++seen[i];
            byThread[t] += hi - lo;
        });
        for (int i = 0; i < n; ++i) ASSERT_EQ(seen[i], 1) << "item " << i << " of " << n;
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
    if (child == 0) _exit(pool.inThisProcess() ? 1 : 0);  // the child: no workers of its own
    int status = -1;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the forked child took the pool for its own";
}

namespace {
// A job in which the worker, once in, is held up 50 ms inside its first chunk (the caller is slow
// enough that the worker gets in): the caller waits for it. True when the worker took part.
bool jobWithAHeldUpWorker(WorkerPool& pool) {
    std::atomic<bool> holdUp{true};
    pool.forChunks(100, 1, [&](int, int, int t) {
        if (t == 0) std::this_thread::sleep_for(std::chrono::microseconds(100));
        else if (holdUp.exchange(false)) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    });
    return !holdUp.load();
}
// A job slow on the caller (200 chunks of 100 us): the items the worker did, 0 if it was not asked.
long workerShare(WorkerPool& pool) {
    std::atomic<long> byWorker{0};
    pool.forChunks(200, 1, [&](int, int, int t) {
        if (t == 0) std::this_thread::sleep_for(std::chrono::microseconds(100));
        else ++byWorker;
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
