#include "ooze/memory_budget.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "ooze/thread_pool.hpp"
#include "world_state.hpp"

namespace ooze {

namespace {

// Bytes per particle, measured at a million particles by `ooze bench`
// (peak RSS over particles: 204 for water, 341 for slime), rounded up.
constexpr double kFluidParticleBytes = 220;
constexpr double kSpringParticleBytes = 360;
// An id's entries in the id-to-index map and the spring rows' per-id arrays.
constexpr double kIdBytes = 16;
// A grid cell's start offset, each thread's count of it (neighbour_grid.hpp)
// and the sort's scratch, in 4-byte words: a 20M-cell grid on 2 threads
// peaked at 313 MB over the process's 10.
constexpr double grid_cell_bytes(int threads) {
  return 4.0 * (2 + threads);
}
// Each pair of materials: cohesion, viscosities, attraction (world_state.hpp).
constexpr double kMaterialPairBytes = 24;
// A body's ghost particle (body_ghosts.cpp): its lattice entry (16 bytes) and
// its per-pass arrays and grid entries (48), and while the lattice is built,
// the hash map of the band twice as deep (two entries of some 48 bytes).
constexpr double kGhostBytes = 160;

double physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
}

double& limit() {
  static double bytes = 0.75 * physical_memory();
  return bytes;
}

std::string megabytes(double bytes) {
  char text[32];
  if (bytes < 1e9)
    std::snprintf(text, sizeof text, "%.0f MB", std::ceil(bytes / 1e6));
  else
    std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
  return text;
}

}  // namespace

MemoryNeed memory_need(const WorldConfig& c, double particles,
                       const std::vector<int>& used_materials) {
  MemoryNeed need;
  need.capped_by_sources = !c.sources.empty();
  need.particles =
      need.capped_by_sources ? static_cast<double>(c.settings.particle_cap) : particles;
  bool any_springs = false;
  for (const int m : used_materials)
    any_springs = any_springs || c.materials[static_cast<size_t>(m)].springs != SpringMode::kNone;
  // A spring material in use gives every particle a spring row: all are counted.
  need.spring_particles = any_springs ? need.particles : 0;
  const WorldSettings& s = c.settings;
  need.grid_cells = std::ceil(2.0 * s.width / s.h) * std::ceil(static_cast<double>(s.height) / s.h);
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  need.threads = std::min(c.threads > 0 ? c.threads : hardware, ThreadPool::kMaxThreads);
  need.materials = static_cast<int>(c.materials.size());
  for (const BodyDef& b : c.bodies)
    need.ghosts += detail::ghost_count_bound(b, s);
  return need;
}

MemoryNeed memory_need(const WorldConfig& c) {
  std::vector<bool> used(c.materials.size(), false);
  for (const ParticleInit& p : c.particles)
    if (p.material >= 0 && static_cast<size_t>(p.material) < used.size()) used[p.material] = true;
  for (const Source& src : c.sources)
    if (src.material >= 0 && static_cast<size_t>(src.material) < used.size())
      used[src.material] = true;
  std::vector<int> used_materials;
  for (size_t m = 0; m < used.size(); ++m)
    if (used[m]) used_materials.push_back(static_cast<int>(m));
  return memory_need(c, static_cast<double>(c.particles.size()), used_materials);
}

MemoryEstimate estimate_memory(const MemoryNeed& need) {
  MemoryEstimate e;
  e.particles = (need.particles - need.spring_particles) * kFluidParticleBytes +
                need.spring_particles * kSpringParticleBytes + need.extra_ids * kIdBytes;
  e.grid = need.grid_cells * grid_cell_bytes(need.threads);
  e.tables = static_cast<double>(need.materials) * need.materials * kMaterialPairBytes;
  e.bodies = need.ghosts * kGhostBytes;
  return e;
}

double memory_limit() {
  return limit();
}

void set_memory_limit(double bytes) {
  if (bytes > 0) limit() = bytes;
}

std::string memory_key(const MemoryNeed& need) {
  const MemoryEstimate e = estimate_memory(need);
  if (need.ghosts > kMaxParticles) return "bodies";
  if (e.bodies > e.particles && e.bodies > e.grid && e.bodies > e.tables) return "bodies";
  if (e.grid >= e.particles && e.grid >= e.tables) return "domain";
  if (e.tables >= e.particles) return "materials";
  return need.capped_by_sources ? "particle_cap" : "blocks";
}

std::string memory_problem(const MemoryNeed& need) {
  if (need.ghosts > kMaxParticles) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "needs up to %.0f ghost particles for its bodies' surfaces "
                  "(relaxation.body_boundary \"ghosts\"), more than %.0f",
                  need.ghosts, static_cast<double>(kMaxParticles));
    return text;
  }
  const MemoryEstimate e = estimate_memory(need);
  if (e.total() <= limit()) return "";
  char parts[260];
  std::snprintf(parts, sizeof parts,
                "%.0f particles: %s, neighbour grid: %s, material tables: %s%s%s", need.particles,
                megabytes(e.particles).c_str(), megabytes(e.grid).c_str(),
                megabytes(e.tables).c_str(), need.ghosts > 0 ? ", body ghosts: " : "",
                need.ghosts > 0 ? megabytes(e.bodies).c_str() : "");
  return "needs about " + megabytes(e.total()) + " of memory (" + parts +
         "), more than the limit of " + megabytes(limit()) +
         " (--max-memory; by default 75% of this machine's memory)";
}

}  // namespace ooze
