// Small helpers shared by the solver tests: worlds built in code.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "ooze/material.hpp"
#include "ooze/stats.hpp"
#include "ooze/world.hpp"

namespace ooze::test {

struct Vec2d {
  double x = 0, y = 0;
};

inline int material_index(const std::string& name) {
  const auto& mats = builtin_materials();
  for (size_t i = 0; i < mats.size(); ++i)
    if (mats[i].name == name) return static_cast<int>(i);
  return -1;
}

inline WorldConfig make_config(float width, float height, Vec2 gravity = {0, -9.81f}) {
  WorldConfig c;
  c.materials = builtin_materials();
  c.settings.width = width;
  c.settings.height = height;
  c.settings.gravity = gravity;
  return c;
}

// Fills [x0, x1] x [y0, y1] on the lattice of the config's spacing.
inline void add_rectangle(WorldConfig& c, int material, float x0, float y0, float x1, float y1,
                          Vec2 velocity = {}) {
  const float s = c.settings.spacing;
  for (int j = 0; y0 + (j + 0.5f) * s < y1; ++j)
    for (int i = 0; x0 + (i + 0.5f) * s < x1; ++i)
      c.particles.push_back({{x0 + (i + 0.5f) * s, y0 + (j + 0.5f) * s}, velocity, material});
}

inline void add_circle(WorldConfig& c, int material, Vec2 center, float radius,
                       Vec2 velocity = {}) {
  const float s = c.settings.spacing;
  const int reach = static_cast<int>(radius / s) + 1;
  for (int j = -reach; j <= reach; ++j)
    for (int i = -reach; i <= reach; ++i)
      if ((i * s) * (i * s) + (j * s) * (j * s) <= radius * radius)
        c.particles.push_back({{center.x + i * s, center.y + j * s}, velocity, material});
}

inline void run_seconds(World& w, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / w.settings().time_step));
  for (int k = 0; k < steps && !w.failed(); ++k)
    w.step();
}

// Root-mean-square particle speed, m/s, over the next `steps` steps (each
// step's mean square, averaged), stopping early if the world fails.
inline double rms_speed_over_steps(World& w, int steps) {
  double sum = 0;
  int samples = 0;
  for (; samples < steps && !w.failed(); ++samples) {
    w.step();
    double squares = 0;
    for (size_t i = 0; i < w.particle_count(); ++i)
      squares += w.vx()[i] * w.vx()[i] + w.vy()[i] * w.vy()[i];
    sum += squares / static_cast<double>(w.particle_count());
  }
  return std::sqrt(sum / (samples > 0 ? samples : 1));
}

// The world as World::save writes it and World::load reads it back.
inline World saved_and_loaded(const World& w) {
  std::stringstream file;
  w.save(file);
  return World::load(file);
}

// max |a - b| over max |b| over the first n entries: the difference relative
// to the largest value.
inline double relative_difference(const std::vector<float>& a, const std::vector<float>& b,
                                  size_t n) {
  double diff = 0, scale = 0;
  for (size_t i = 0; i < n; ++i) {
    diff = std::max(diff, std::fabs(static_cast<double>(a[i]) - b[i]));
    scale = std::max(scale, std::fabs(static_cast<double>(b[i])));
  }
  return scale > 0 ? diff / scale : diff;
}

// The particles' momentum plus that of the world's bodies, all boxes (kg m/s
// per metre of depth; NaN where a body is not a box).
inline Vec2d linear_momentum_with_boxes(const World& w) {
  Vec2d p;
  for (size_t i = 0; i < w.particle_count(); ++i) {
    const double m = w.particle_mass(w.material_index()[i]);
    p.x += m * w.vx()[i];
    p.y += m * w.vy()[i];
  }
  for (const BodyState& b : w.bodies()) {
    if (b.def.shape != BodyDef::Shape::kBox) return {NAN, NAN};  // boxes' masses only
    const double mass = b.def.density * 4.0 * b.def.half_extents.x * b.def.half_extents.y;
    p.x += mass * b.linear_velocity.x;
    p.y += mass * b.linear_velocity.y;
  }
  return p;
}

// Centre of mass of one material's particles.
inline Vec2 material_center(const World& w, int material) {
  double x = 0, y = 0;
  size_t n = 0;
  for (size_t i = 0; i < w.particle_count(); ++i)
    if (w.material_index()[i] == material) {
      x += w.x()[i];
      y += w.y()[i];
      ++n;
    }
  return n ? Vec2{static_cast<float>(x / n), static_cast<float>(y / n)} : Vec2{};
}

}  // namespace ooze::test
