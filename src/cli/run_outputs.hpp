// What `ooze run` writes: the JSON report, the per-frame CSV statistics, the
// particle CSV snapshots, and the progress display.
#pragma once

#include <chrono>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "app/run_report.hpp"
#include "ooze/stats.hpp"
#include "ooze/world.hpp"

namespace ooze::cli {

using app::hex_hash;
using app::RunSummary;

// --report FILE.json: app::run_report_json.
void write_report(const std::string& path, const World& world, const std::vector<int>& materials,
                  const RunSummary& summary);

// --stats FILE.csv: a header, then one row per frame.
class StatsWriter {
 public:
  StatsWriter(const std::string& path, const World& world, const std::vector<int>& materials);
  void write_row(const World& world);
  // Writes what is buffered; throws if any of the file could not be written.
  void finish();

 private:
  std::ofstream out_;
  std::string path_;
  std::vector<int> materials_;
};

// --dump DIR: DIR/particles_NNNNNN.csv with id,material,x,y,vx,vy,density.
void write_particle_dump(const std::string& path, const World& world);

// One row per body: name,shape,density,dynamic,x,y,angle,vx,vy,angular_velocity,
// min_x,min_y,max_x,max_y (its axis-aligned bounds).
void write_body_dump(const std::string& path, const World& world);

// A progress bar on a terminal, plain lines otherwise.
class Progress {
 public:
  Progress(double sim_seconds, bool quiet);
  void update(const World& world, bool force = false);
  void finish();

 private:
  double total_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
  int last_decile_ = -1;
  int64_t steps_at_start_ = -1;
};

}  // namespace ooze::cli
