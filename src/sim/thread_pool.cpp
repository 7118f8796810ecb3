#include "ooze/thread_pool.hpp"

#include <algorithm>

namespace ooze {

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 1; i < threads; ++i)
    workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& worker : workers_)
    worker.join();
}

// Takes chunks until none are left. Called with mutex_ held; releases it while working.
void ThreadPool::run_chunks() {
  while (next_chunk_ < chunks_) {
    const size_t chunk = next_chunk_++;
    const size_t begin = job_begin_ + chunk * job_grain_;
    const size_t end = std::min(job_end_, begin + job_grain_);
    const auto* job = job_;
    mutex_.unlock();
    (*job)(begin, end);
    mutex_.lock();
    if (++chunks_done_ == chunks_) done_.notify_all();
  }
}

void ThreadPool::worker_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  uint64_t seen = generation_;
  while (true) {
    wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) return;
    seen = generation_;
    run_chunks();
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
  std::unique_lock<std::mutex> lock(mutex_);
  job_ = &fn;
  job_begin_ = begin;
  job_end_ = end;
  job_grain_ = grain;
  next_chunk_ = 0;
  chunks_ = chunks;
  chunks_done_ = 0;
  ++generation_;
  wake_.notify_all();
  run_chunks();
  done_.wait(lock, [&] { return chunks_done_ == chunks_; });
  job_ = nullptr;
}

}  // namespace ooze
