#include "cli/bench_workloads.hpp"

#include <cmath>

#include "ooze/material.hpp"

namespace ooze::cli {

bool parse_workload(const std::string& name, Workload* out) {
  if (name == "water")
    *out = Workload::kWater;
  else if (name == "slime")
    *out = Workload::kSlime;
  else if (name == "bodies")
    *out = Workload::kBodies;
  else
    return false;
  return true;
}

const char* workload_name(Workload w) {
  switch (w) {
    case Workload::kWater:
      return "water";
    case Workload::kSlime:
      return "slime";
    case Workload::kBodies:
      return "bodies";
  }
  return "?";
}

WorldConfig make_bench_config(Workload workload, size_t particles, int threads, int substeps) {
  WorldConfig c;
  c.materials = builtin_materials();
  int material = 0;
  for (size_t m = 0; m < c.materials.size(); ++m)
    if (c.materials[m].name == (workload == Workload::kSlime ? "slime" : "water"))
      material = static_cast<int>(m);
  // A square column of water 1 m wide, filling the lower-left quarter of a
  // 2 m tank, at the resolution that makes it N particles: the same physical
  // dam break at every N. (At the default 2 cm spacing a million particles
  // would be a 20 m column, which this soft water compresses by a third.)
  // h stays 3 spacings (24 neighbours at rest), and the step shrinks with h so
  // that a step keeps about as many substeps as at the default h.
  const size_t columns = static_cast<size_t>(std::ceil(std::sqrt(static_cast<double>(particles))));
  const float s = 1.0f / static_cast<float>(columns);
  const WorldSettings defaults;
  c.settings.spacing = s;
  c.settings.h = 3.0f * s;
  c.settings.time_step = defaults.time_step * (c.settings.h / defaults.h);
  const float side = 2.0f * columns * s;
  c.settings.width = side;
  c.settings.height = side;
  c.settings.particle_cap = static_cast<int64_t>(particles) + 1000;
  if (substeps > 0) c.settings.substeps.fixed = substeps;
  c.threads = threads;
  for (size_t k = 0; k < particles; ++k) {
    const size_t i = k % columns, j = k / columns;
    c.particles.push_back({{(i + 0.5f) * s, (j + 0.5f) * s}, {0, 0}, material});
  }
  if (workload == Workload::kBodies) {
    // 100 boxes in a 10 x 10 grid over the empty right half: they fall into
    // the wave as it arrives.
    const float size = side / 40.0f;
    for (int k = 0; k < 100; ++k) {
      BodyDef b;
      b.name = "box" + std::to_string(k);
      b.half_extents = {0.5f * size, 0.5f * size};
      b.position = {side * (0.55f + 0.04f * (k % 10)), side * (0.35f + 0.06f * (k / 10))};
      b.density = (k % 2) ? 400.0f : 1500.0f;
      c.bodies.push_back(b);
    }
  }
  return c;
}

}  // namespace ooze::cli
