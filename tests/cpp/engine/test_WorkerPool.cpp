#include "engine/WorkerPool.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

using namespace pe;

TEST(WorkerPool, EveryThreadRunsEachJobExactlyOnce) {
    for (int threads = 1; threads <= 4; ++threads) {
        WorkerPool pool(threads);
        ASSERT_EQ(pool.size(), threads);
        std::vector<long> runs(threads, 0);
        const int jobs = 20000;
        for (int j = 0; j < jobs; ++j) pool.run([&](int t) { ++runs[t]; });
        for (int t = 0; t < threads; ++t) EXPECT_EQ(runs[t], jobs) << "thread " << t << " of " << threads;
    }
}

TEST(WorkerPool, TheCallerSeesWhatTheWorkersWrote) {
    WorkerPool pool(3);
    std::vector<int> x(30001);
    for (int round = 1; round <= 200; ++round) {
        pool.run([&](int t) {
            const std::pair<int, int> b = WorkerPool::block(int(x.size()), t, pool.size());
            for (int i = b.first; i < b.second; ++i) x[i] = round;
        });
        for (int i = 0; i < int(x.size()); ++i) ASSERT_EQ(x[i], round) << "item " << i << ", round " << round;
    }
}

TEST(WorkerPool, SleepingWorkersWakeForTheNextJob) {
    // Workers that stopped spinning (1e-4 s) must still get every job: a lost wake-up would hang
    // here or skip a count.
    WorkerPool pool(2, 1e-4);
    long runs[2] = {0, 0};
    for (int j = 0; j < 300; ++j) {
        if (j % 3 == 0) std::this_thread::sleep_for(std::chrono::microseconds(j % 2 ? 2000 : 150));
        pool.run([&](int t) { ++runs[t]; });
    }
    EXPECT_EQ(runs[0], 300);
    EXPECT_EQ(runs[1], 300);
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
        spinning.run([](int) {});
    }  // joined while spinning: must not wait the 10 s out
    WorkerPool sleeping(2, 1e-4);
    sleeping.run([](int) {});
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
        if (n >= 1000) EXPECT_LE(byThread[1], 64) << n << " items: the held-up thread should have done one chunk";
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
