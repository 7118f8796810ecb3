// The report of a run (`ooze run --report`, `World.stats()` in Python): the
// counters, statistics, bodies and failure of a World as JSON.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ooze/world.hpp"

namespace ooze::app {

// A state hash as 16 lowercase hexadecimal digits, as every report prints it.
std::string hex_hash(uint64_t hash);

// What the world does not know about its run.
struct RunSummary {
  double wall_seconds = 0;
  int threads = 1;
  int export_frames = -1;     // with --export or --dump; -1 when there was none
  double export_seconds = 0;  // the wall time of writing them, within wall_seconds
};

// The report as JSON text (docs/CLI.md, "The report"), indented by indent
// spaces; per-material entries for the given material indices.
std::string run_report_json(const World& world, const std::vector<int>& materials,
                            const RunSummary& summary, int indent);

}  // namespace ooze::app
