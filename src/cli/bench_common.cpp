#include "cli/bench_common.hpp"
#include "thread_flag.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <stdexcept>
#include <string>

namespace ooze::cli {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

bool thread_counts_ok(const std::vector<int>& threads) {
  for (int t : threads)
    if (!thread_flag_ok("ooze bench", t, false)) return false;
  return true;
}

int64_t peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<int64_t>(usage.ru_maxrss) * 1024;
}

std::string physics_failure(const World& world, const WorldStats& stats) {
  constexpr double kMaxDensityError = 0.10;
  if (world.failed()) return world.failure().reason;
  if (stats.nan_count > 0) return "NaN";
  if (stats.outside_count > 0) return "particles outside the domain";
  if (stats.density_error_mean > kMaxDensityError) return "density error over 10%";
  return "";
}

nlohmann::json run_in_child(const std::function<nlohmann::json()>& measure,
                            const nlohmann::json& identity) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("cannot make a pipe");
  std::cout.flush();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    std::string text;
    try {
      text = measure().dump();
    } catch (const std::exception& e) {
      text = nlohmann::json{{"error", e.what()}}.dump();
    }
    size_t done = 0;
    while (done < text.size()) {
      const ssize_t k = write(fds[1], text.data() + done, text.size() - done);
      if (k <= 0) break;
      done += static_cast<size_t>(k);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buf[4096];
  for (ssize_t k; (k = read(fds[0], buf, sizeof buf)) > 0;)
    text.append(buf, static_cast<size_t>(k));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || j.contains("error")) {
    nlohmann::json f = identity;
    f["failed"] = true;
    f["failure"] = j.is_discarded() ? "the run crashed (status " + std::to_string(status) + ")"
                                    : j["error"].get<std::string>();
    return f;
  }
  return j;
}

}  // namespace ooze::cli
