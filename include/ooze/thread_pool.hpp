// The one parallel seam of the solver: parallel_for over index ranges.
//
// Work is cut into chunks whose boundaries depend only on the range and the
// grain, never on the number of threads, and each chunk writes only its own
// outputs. So results are bit-identical for any thread count (DESIGN.md 3).
#pragma once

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
  void worker_loop();
  void run_chunks();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(size_t, size_t)>* job_ = nullptr;
  size_t job_begin_ = 0, job_end_ = 0, job_grain_ = 1;
  size_t next_chunk_ = 0, chunks_ = 0, chunks_done_ = 0;
  uint64_t generation_ = 0;
  bool stopping_ = false;
};

}  // namespace ooze
