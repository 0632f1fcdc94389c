#include "skeleton/parallel.h"

#include <algorithm>

namespace vkskel::skeleton {

WorkerPool::WorkerPool(int threads) {
    // Default to the hardware, never more than a sane number of threads.
    int count = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
    count = std::clamp(count, 1, 64);
    for (int t = 1; t < count; ++t) m_workers.emplace_back([this, t] { worker_loop(t); });
}

WorkerPool::~WorkerPool() {
    // Wake every worker with the stop flag and wait for them to leave.
    {
        std::lock_guard lock(m_mutex);
        m_stop = true;
    }
    m_start.notify_all();
    for (std::thread& worker : m_workers) worker.join();
}

void WorkerPool::worker_loop(int thread) {
    unsigned long seen = 0;
    for (;;) {
        // Wait for a new generation of work (or the stop flag).
        const std::function<void(int)>* job = nullptr;
        {
            std::unique_lock lock(m_mutex);
            m_start.wait(lock, [&] { return m_stop || m_generation != seen; });
            if (m_stop) return;
            seen = m_generation;
            job = m_job;
        }
        (*job)(thread);
        // Report completion; the last one wakes the caller.
        std::lock_guard lock(m_mutex);
        if (--m_pending == 0) m_done.notify_one();
    }
}

void WorkerPool::run_all(const std::function<void(int)>& fn) {
    if (m_workers.empty()) {
        fn(0);
        return;
    }
    // Publish the job, run our share, then wait for the workers' shares.
    {
        std::lock_guard lock(m_mutex);
        m_job = &fn;
        m_pending = static_cast<int>(m_workers.size());
        ++m_generation;
    }
    m_start.notify_all();
    fn(0);
    std::unique_lock lock(m_mutex);
    m_done.wait(lock, [&] { return m_pending == 0; });
    m_job = nullptr;
}

void WorkerPool::for_chunks(size_t n, size_t min_parallel,
                            const std::function<void(int, size_t, size_t)>& fn) {
    if (n == 0) return;
    const size_t threads = static_cast<size_t>(size());
    if (threads == 1 || n < std::max<size_t>(min_parallel, 2)) {
        fn(0, 0, n);
        return;
    }
    // One contiguous chunk per thread.
    run_all([&](int thread) {
        const size_t t = static_cast<size_t>(thread);
        const size_t begin = n * t / threads, end = n * (t + 1) / threads;
        if (begin < end) fn(thread, begin, end);
    });
}

}  // namespace vkskel::skeleton
