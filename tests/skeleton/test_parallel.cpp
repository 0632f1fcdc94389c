// The worker pool: every chunk runs once, on every thread, both when jobs follow each other
// closely (the waits spin) and when the pool has been idle long enough for its threads to sleep.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "skeleton/parallel.h"

namespace vkskel::skeleton {
namespace {

// Runs `jobs` jobs of n items, pausing `gap` between them; checks each item ran once per job.
void run_jobs(WorkerPool& pool, int jobs, size_t n, std::chrono::microseconds gap) {
    std::vector<std::atomic<int>> runs(n);
    std::vector<int> threads_seen(static_cast<size_t>(pool.size()), 0);
    for (int job = 0; job < jobs; ++job) {
        pool.for_chunks(n, 2, [&](int thread, size_t begin, size_t end) {
            ++threads_seen[static_cast<size_t>(thread)];
            for (size_t i = begin; i < end; ++i) runs[i].fetch_add(1);
        });
        if (gap.count() > 0) std::this_thread::sleep_for(gap);
    }
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), jobs) << "item " << i;
    for (int seen : threads_seen) EXPECT_EQ(seen, jobs);
}

TEST(WorkerPool, ManyShortJobsRunEveryChunkOnce) {
    WorkerPool pool(3);
    run_jobs(pool, 20000, 7, std::chrono::microseconds(0));
}

TEST(WorkerPool, JobsAfterIdleWakeTheSleepingThreads) {
    // Gaps well beyond the spin: each job starts with the workers asleep.
    WorkerPool pool(2);
    run_jobs(pool, 50, 1000, std::chrono::microseconds(2000));
}

TEST(WorkerPool, SmallJobsRunOnTheCaller) {
    WorkerPool pool(2);
    int calls = 0;
    pool.for_chunks(10, 100, [&](int thread, size_t begin, size_t end) {
        EXPECT_EQ(thread, 0);
        EXPECT_EQ(begin, 0u);
        EXPECT_EQ(end, 10u);
        ++calls;
    });
    EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace vkskel::skeleton
