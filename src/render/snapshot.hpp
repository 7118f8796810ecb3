// What the renderer draws: a copy of the world's particles, bodies and walls
// taken between steps, so that the simulation thread can go on stepping while
// a frame is drawn (the renderer never touches a World).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ooze/vec2.hpp"

namespace ooze {
class World;
}

namespace ooze::render {

struct Rgb {
  float r = 0, g = 0, b = 0;
};

struct ShapeOutline {
  std::vector<Vec2> points;  // a closed convex polygon, counter-clockwise, world coordinates
  Vec2 center;
  Vec2 marker;  // a point on the rim that turns with the shape (circles show rotation)
  bool dynamic = true;
};

struct Snapshot {
  float width = 1, height = 1;  // domain [0, width] x [0, height], m
  float h = 0.06f, spacing = 0.02f;
  double time = 0;
  std::vector<float> x, y, vx, vy;
  std::vector<uint16_t> material;
  std::vector<float> density_ratio;  // rho / rho0 per particle, when asked for
  std::vector<Rgb> material_colors;
  std::vector<std::string> material_names;
  std::vector<Vec2> spring_ends;  // pairs of end points, when asked for
  std::vector<ShapeOutline> bodies;
  std::vector<ShapeOutline> obstacles;
  size_t particle_count() const { return x.size(); }
};

struct SnapshotOptions {
  bool densities = false;
  bool springs = false;
};

// Copies what the renderer needs. Densities cost a neighbour pass; springs a map of ids.
void take_snapshot(const World& world, const SnapshotOptions& options, Snapshot* out);

// The parts of a snapshot on their own (the frame export writes them):
// each body's outline, and each spring's two end points, in pairs.
std::vector<ShapeOutline> body_outlines(const World& world);
std::vector<Vec2> spring_end_points(const World& world);

}  // namespace ooze::render
