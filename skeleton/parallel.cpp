#include "skeleton/parallel.h"

#include <algorithm>
#include <chrono>

namespace vkskel::skeleton {

namespace {

// How long a wait spins (yielding, so that it also makes way for the thread it waits for when
// the machine has more threads than cores) before it sleeps.
constexpr auto k_spin = std::chrono::microseconds(50);

}  // namespace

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

template <class Done>
void WorkerPool::wait_for(Done&& done, std::condition_variable& cv, int& sleepers) {
    const auto until = std::chrono::steady_clock::now() + k_spin;
    for (int spin = 1; !done(); ++spin) {
        std::this_thread::yield();
        if (spin % 16 == 0 && std::chrono::steady_clock::now() > until) {
            // The flag that done() reads is changed before the other side takes the mutex
            // to see whether anyone sleeps, so the predicate, read under it, cannot miss it.
            std::unique_lock lock(m_mutex);
            ++sleepers;
            cv.wait(lock, done);
            --sleepers;
            return;
        }
    }
}

void WorkerPool::worker_loop(int thread) {
    unsigned long seen = 0;
    for (;;) {
        // Wait for a new generation of work (or the stop flag).
        wait_for([&] { return m_stop.load() || m_generation.load() != seen; }, m_start,
                 m_sleeping_workers);
        if (m_stop.load()) return;
        seen = m_generation.load();
        (*m_job)(thread);
        // Report completion; the last one wakes the caller if it sleeps.
        if (m_pending.fetch_sub(1) == 1) {
            std::lock_guard lock(m_mutex);
            if (m_sleeping_caller) m_done.notify_one();
        }
    }
}

void WorkerPool::run_all(const std::function<void(int)>& fn) {
    if (m_workers.empty()) {
        fn(0);
        return;
    }
    // Publish the job, run our share, then wait for the workers' shares.
    m_job = &fn;
    m_pending = static_cast<int>(m_workers.size());
    {
        std::lock_guard lock(m_mutex);
        ++m_generation;
        if (m_sleeping_workers) m_start.notify_all();
    }
    fn(0);
    wait_for([&] { return m_pending.load() == 0; }, m_done, m_sleeping_caller);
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
