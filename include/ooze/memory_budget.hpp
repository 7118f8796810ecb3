// What a world will take of the machine's memory, estimated before anything
// is allocated, and the limit it must stay under (docs/SCENES.md, "Memory").
#pragma once

#include <string>
#include <vector>

#include "ooze/world_config.hpp"

namespace ooze {

// What a world's memory grows with.
struct MemoryNeed {
  double particles = 0;            // the most it will hold: its particles, or the cap with sources
  double spring_particles = 0;     // of those, the ones of a spring material
  bool capped_by_sources = false;  // particles is the cap because sources can fill it
  double grid_cells = 0;           // of the neighbour grid
  int threads = 1;                 // each thread keeps its own count per grid cell
  int materials = 1;               // each pair has its constants
  double extra_ids = 0;  // ids issued beyond one per particle (a saved world's): index arrays
  double ghosts = 0;     // bodies' ghost particles (relaxation.body_boundary "ghosts"), a bound
};

struct MemoryEstimate {
  double particles = 0, grid = 0, tables = 0, bodies = 0;  // bytes, by what they are for
  double total() const { return particles + grid + tables + bodies; }
};

// From a world's configuration: its particles and the materials they and the
// sources use.
MemoryNeed memory_need(const WorldConfig& config);
// For a scene before its particles are filled: their count and the materials used.
MemoryNeed memory_need(const WorldConfig& config, double particles,
                       const std::vector<int>& used_materials);
MemoryEstimate estimate_memory(const MemoryNeed& need);

// The most a world may need, in bytes: by default 75% of physical memory.
double memory_limit();
void set_memory_limit(double bytes);  // > 0

// Why a world with this need would not fit under the limit, or would take
// more ghost particles than kMaxParticles to build, or "" if neither.
// The message gives the estimate and the part that dominates it.
std::string memory_problem(const MemoryNeed& need);

// The scene key responsible for the largest part of the estimate: "blocks",
// "particle_cap", "domain", "materials" or "bodies".
std::string memory_key(const MemoryNeed& need);

}  // namespace ooze
