// The --threads flag's one check, for every command that takes it.
#pragma once

#include <iostream>

#include "ooze/thread_pool.hpp"

namespace ooze::cli {

// 0 means all cores where allow_all is set; above the pool's share count the
// extra threads would be dropped without a word, so they are refused.
inline bool thread_flag_ok(const char* cmd, int threads, bool allow_all = true) {
  const int least = allow_all ? 0 : 1;
  if (threads >= least && threads <= ThreadPool::kMaxThreads) return true;
  std::cerr << cmd << ": --threads must be " << (allow_all ? "0 (all cores)" : "1") << " to "
            << ThreadPool::kMaxThreads << ", got " << threads << "\n";
  return false;
}

}  // namespace ooze::cli
