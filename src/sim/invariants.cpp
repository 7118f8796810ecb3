// The invariants of invariants.hpp, each checked in O(particles + springs).
#include "invariants.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "simd.hpp"
#include "world_state.hpp"

namespace ooze::detail {

namespace {

std::string at(const char* what, size_t i) {
  return std::string(what) + " (particle index " + std::to_string(i) + ")";
}

std::string array_problem(const WorldState& s) {
  const Particles& p = s.p;
  const size_t n = s.n();
  if (p.y.size() != n || p.vx.size() != n || p.vy.size() != n || p.material.size() != n ||
      p.id.size() != n || p.life.size() != n || p.newborn.size() != n)
    return "particle arrays of different lengths";
  for (size_t i = 0; i < n; ++i)
    if (p.material[i] >= s.nmat()) return at("a material index past the material table", i);
  return "";
}

std::string id_problem(const WorldState& s) {
  const std::vector<uint32_t>& id = s.p.id;
  size_t mapped = 0;
  for (const uint32_t index : s.index_of_id)
    mapped += index != kNoIndex;
  if (mapped != s.n())
    return "index_of_id maps " + std::to_string(mapped) + " ids, not one per particle";
  for (size_t i = 0; i < s.n(); ++i) {
    if (id[i] >= s.next_id) return at("an id at or past next_id", i);
    if (id[i] >= s.index_of_id.size() || s.index_of_id[id[i]] != i)
      return at("an id that index_of_id does not map to its particle (a duplicate id?)", i);
  }
  return "";
}

// The grid's own bookkeeping: a cell for every particle, the cells' ranges in
// order and holding each particle of the cell.
std::string grid_problem(const WorldState& s) {
  const NeighbourGrid& g = s.grid;
  if (g.row_begin(g.ny()) != s.n()) return "the grid holds a different number of particles";
  for (size_t i = 0; i < s.n(); ++i) {
    const uint32_t cell = g.particle_cell(i);
    if (cell >= g.cell_count() || i < g.cell_begin(cell) || i >= g.cell_end(cell))
      return at("a particle outside its cell's range of the grid", i);
  }
  return "";
}

std::string spring_problem(const WorldState& s) {
  size_t total = 0;
  for (uint32_t a = 0; a < s.springs.ids(); ++a) {
    const Springs::Row row = s.springs.row(a);
    if (row.count == 0) continue;
    total += row.count;
    const std::string where = "the springs of id " + std::to_string(a);
    if (a >= s.index_of_id.size() || s.index_of_id[a] == kNoIndex)
      return where + ": its particle is gone";
    for (uint32_t k = 0; k < row.count; ++k) {
      const uint32_t b = row.partner[k];
      if (b <= a)
        return where + ": a partner with a lower id (each spring is in its lower id's row)";
      if (b >= s.index_of_id.size() || s.index_of_id[b] == kNoIndex)
        return where + ": partner " + std::to_string(b) + " is gone";
      if (!std::isfinite(row.rest[k]) || row.rest[k] < 0)
        return where + ": a rest length that is negative or not finite";
    }
  }
  if (total != s.springs.stored()) return "the spring rows do not add up to the springs stored";
  return "";
}

// A padded copy made for this substep's particles ends in kLanes entries of
// its sentinel, which a vectorised loop must never overwrite.
std::string padding_problem(const WorldState& s) {
  struct Copy {
    const char* name;
    const std::vector<float>& values;
    float pad;
  };
  const Copy copies[] = {{"padded.x", s.padded.x, kPaddingPosition},
                         {"padded.y", s.padded.y, kPaddingPosition},
                         {"padded.vx", s.padded.vx, 0.0f},
                         {"padded.vy", s.padded.vy, 0.0f},
                         {"padded.mass", s.padded.mass, 1.0f}};
  for (const Copy& c : copies) {
    if (c.values.size() != s.n() + simd::kLanes) continue;  // not made for these particles
    for (size_t k = s.n(); k < c.values.size(); ++k)
      if (c.values[k] != c.pad) return std::string("the padding of ") + c.name + " was overwritten";
  }
  return "";
}

std::string scratch_problem(const WorldState& s) {
  return s.arena.idle() ? "" : "a scratch array still lent after its pass";
}

std::string finite_problem(const WorldState& s) {
  if (s.failed) return "";  // a failed world keeps its NaN or blow-up, reported
  const Particles& p = s.p;
  for (size_t i = 0; i < s.n(); ++i)
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.vx[i]) ||
        !std::isfinite(p.vy[i]))
      return at("a position or velocity that is not finite in a world that has not failed", i);
  return "";
}

}  // namespace

void invariant_broken(const char* condition, const std::string& what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: invariant broken: %s\n  %s\n", file, line, condition, what.c_str());
  std::abort();
}

std::string world_invariant_problem(const WorldState& s) {
  for (auto check : {array_problem, id_problem, spring_problem, grid_problem, padding_problem,
                     scratch_problem, finite_problem}) {
    std::string problem = check(s);
    if (!problem.empty()) return problem;
  }
  return "";
}

std::string sort_problem(const WorldState& s) {
  for (size_t i = 0; i < s.n(); ++i)
    if (s.grid.cell_of(s.p.x[i], s.p.y[i]) != s.grid.particle_cell(i))
      return at("a particle out of the grid's cell order", i);
  return grid_problem(s);
}

void validate_sort(const WorldState& s) {
  const std::string problem = sort_problem(s);
  OOZE_ASSERT(problem.empty(), problem);
  (void)problem;
}

void validate_world(const WorldState& s) {
  const std::string problem = world_invariant_problem(s);
  OOZE_ASSERT(problem.empty(), problem);
  (void)problem;
}

}  // namespace ooze::detail
