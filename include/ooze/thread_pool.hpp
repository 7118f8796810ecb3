// The one parallel seam of the solver: parallel_for over index ranges.
//
// Work is cut into chunks whose boundaries depend only on the range and the
// grain, never on the number of threads, and each chunk writes only its own
// outputs. So results are bit-identical for any thread count
// (docs/ARCHITECTURE.md section 4).
//
// A substep makes some thirty parallel_for calls, a few hundred microseconds
// apart. Waking a sleeping worker through a condition variable took about
// 14 microseconds a call, so workers spin for a while before they sleep, and
// chunks are taken with atomic counters instead of a lock.
//
// Each thread first takes the chunks of its own contiguous share of the range,
// then helps with the others'. So in pass after pass the same thread touches
// the same particles, which stay in its core's cache; with chunks handed out
// first come, first served, half of every pass's data came from the other
// core's cache, and the memory-bound passes ran slower on two threads than
// on one.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ooze {

class ThreadPool {
 public:
  // The most threads a pool runs; a larger request gets this many.
  static constexpr int kMaxThreads = 64;

  // threads <= 0 means all hardware threads.
  explicit ThreadPool(int threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls fn(chunk_begin, chunk_end) for consecutive chunks of at most grain
  // indices covering [begin, end), on all threads, and returns when all are done.
  void parallel_for(size_t begin, size_t end, size_t grain,
                    const std::function<void(size_t, size_t)>& fn);

  // The number of chunks parallel_for makes of a range: for per-chunk partial
  // results that are then combined in chunk order (deterministic reductions).
  static size_t chunk_count(size_t begin, size_t end, size_t grain) {
    return end > begin ? (end - begin + grain - 1) / grain : 0;
  }

 private:
  static constexpr int kMaxShares = kMaxThreads;  // one share of a job per thread
  // The next chunk of a thread's share, alone on its cache line.
  struct alignas(64) ShareCursor {
    std::atomic<size_t> next{0};
  };
  // One parallel_for call; it lives on the caller's stack until no worker holds it.
  struct Job {
    const std::function<void(size_t, size_t)>* fn = nullptr;
    size_t begin = 0, end = 0, grain = 1, chunks = 0;
    int shares = 1;  // share k holds chunks [k chunks / shares, (k + 1) chunks / shares)
    ShareCursor cursor[kMaxShares];
    std::atomic<size_t> done{0};
  };

  void worker_loop(int index);
  static void run_chunks(Job& job, int self);

  std::vector<std::thread> workers_;
  std::atomic<Job*> job_{nullptr};
  std::atomic<int> active_{0};  // workers that may be holding job_
  std::atomic<uint64_t> generation_{0};
  std::atomic<bool> stopping_{false};
  std::mutex mutex_;  // for sleeping only
  std::condition_variable wake_;
};

}  // namespace ooze
