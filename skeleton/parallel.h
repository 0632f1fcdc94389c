#pragma once
// A small pool of worker threads for the data-parallel stages: the caller takes part, work is
// split into one contiguous chunk per thread, and small jobs run on the caller alone. Waits
// yield-spin for up to 50 µs before they sleep: the collapse hands out thousands of short jobs,
// and waking a sleeping thread costs more than most of them.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace vkskel::skeleton {

// One T per thread, each in cache lines of its own: threads that update their own counters or
// lists all the time would otherwise share the lines where neighbouring ones lie.
template <class T>
class PerThread {
public:
    PerThread() = default;
    explicit PerThread(size_t threads, const T& value = T()) : m_slots(threads, Slot{value}) {}
    void resize(size_t threads) { m_slots.resize(threads); }
    size_t size() const { return m_slots.size(); }
    T& operator[](size_t thread) { return m_slots[thread].value; }
    const T& operator[](size_t thread) const { return m_slots[thread].value; }

private:
    struct alignas(64) Slot {
        T value;
    };
    std::vector<Slot> m_slots;
};

// Replaces out with the threads' lists, thread 0's first, and empties them. The first list
// that holds anything is swapped in, not copied (often it is the only one).
template <class T>
void gather_lists(PerThread<std::vector<T>>& lists, std::vector<T>& out) {
    out.clear();
    for (size_t t = 0; t < lists.size(); ++t) {
        if (out.empty()) {
            out.swap(lists[t]);
            continue;
        }
        out.insert(out.end(), lists[t].begin(), lists[t].end());
        lists[t].clear();
    }
}

class WorkerPool {
public:
    // threads <= 0: one per hardware thread.
    explicit WorkerPool(int threads = 0);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    int size() const { return static_cast<int>(m_workers.size()) + 1; }

    // Calls fn(thread, begin, end) on contiguous chunks covering [0, n); on the caller alone
    // (thread 0, one chunk) when n < min_parallel or the pool has one thread.
    void for_chunks(size_t n, size_t min_parallel,
                    const std::function<void(int, size_t, size_t)>& fn);

    // Calls fn(thread) once on every thread of the pool, the caller being thread 0.
    void run_all(const std::function<void(int)>& fn);

private:
    void worker_loop(int thread);
    // Waits until done() holds: spins up to 50 µs, then sleeps on cv (`sleepers` counts
    // the threads asleep there, so that the other side knows to notify).
    template <class Done>
    void wait_for(Done&& done, std::condition_variable& cv, int& sleepers);

    std::vector<std::thread> m_workers;
    std::mutex m_mutex;
    std::condition_variable m_start;
    std::condition_variable m_done;
    const std::function<void(int)>* m_job = nullptr;
    std::atomic<unsigned long> m_generation{0};
    std::atomic<int> m_pending{0};
    std::atomic<bool> m_stop{false};
    int m_sleeping_workers = 0;  // guarded by m_mutex
    int m_sleeping_caller = 0;   // guarded by m_mutex
};

}  // namespace vkskel::skeleton
