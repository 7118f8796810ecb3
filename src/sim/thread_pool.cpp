#include "ooze/thread_pool.hpp"

#include <algorithm>
#include <chrono>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace ooze {

namespace {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

// How long an idle worker spins for the next job before it sleeps: longer than
// the gap between the parallel_for calls of a substep, short enough that an
// idle sandbox or a paused simulation does not hold a core.
constexpr auto kSpinTime = std::chrono::microseconds(200);

}  // namespace

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, kMaxShares);
  for (int i = 1; i < threads; ++i)
    workers_.emplace_back([this, i] { worker_loop(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  for (auto& worker : workers_)
    worker.join();
}

void ThreadPool::run_chunks(Job& job, int self) {
  // Own share first, then the others' in turn.
  for (int k = 0; k < job.shares; ++k) {
    const int share = (self + k) % job.shares;
    const size_t share_end = job.chunks * (share + 1) / job.shares;
    for (;;) {
      const size_t chunk = job.cursor[share].next.fetch_add(1, std::memory_order_relaxed);
      if (chunk >= share_end) break;
      const size_t begin = job.begin + chunk * job.grain;
      (*job.fn)(begin, std::min(job.end, begin + job.grain));
      job.done.fetch_add(1, std::memory_order_release);
    }
  }
}

void ThreadPool::worker_loop(int index) {
  uint64_t seen = 0;
  for (;;) {
    // Wait for a new generation: spin first, then sleep.
    const auto spin_until = std::chrono::steady_clock::now() + kSpinTime;
    for (int spins = 0; generation_.load(std::memory_order_acquire) == seen; ++spins) {
      if ((spins & 63) != 63 || std::chrono::steady_clock::now() < spin_until) {
        cpu_relax();
        continue;
      }
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return generation_.load() != seen; });
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stopping_) return;
    // Announce first, then look: parallel_for clears job_ and then waits for
    // active_ to drop to zero, so a job is never freed while a worker holds it.
    active_.fetch_add(1);
    if (Job* job = job_.load()) run_chunks(*job, index);
    active_.fetch_sub(1);
  }
}

void ThreadPool::parallel_for(size_t begin, size_t end, size_t grain,
                              const std::function<void(size_t, size_t)>& fn) {
  if (end <= begin) return;
  grain = std::max<size_t>(1, grain);
  const size_t chunks = chunk_count(begin, end, grain);
  if (workers_.empty() || chunks == 1) {
    for (size_t c = 0; c < chunks; ++c)
      fn(begin + c * grain, std::min(end, begin + (c + 1) * grain));
    return;
  }
  Job job;
  job.fn = &fn;
  job.begin = begin;
  job.end = end;
  job.grain = grain;
  job.chunks = chunks;
  job.shares = size();
  for (int k = 0; k < job.shares; ++k)
    job.cursor[k].next.store(chunks * k / job.shares, std::memory_order_relaxed);
  job_.store(&job);
  {
    // Under the lock, so that a worker between its check and its sleep does not miss it.
    std::lock_guard<std::mutex> lock(mutex_);
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  run_chunks(job, 0);
  for (int spins = 0; job.done.load(std::memory_order_acquire) < chunks; ++spins) {
    if (spins < 4096)
      cpu_relax();
    else
      std::this_thread::yield();
  }
  job_.store(nullptr);
  while (active_.load() != 0)
    cpu_relax();
}

}  // namespace ooze
