// The particle lattices that fill scene blocks (docs/SCENES.md, "blocks").
//
// A block is described by rows of evenly spaced points rather than by the points
// themselves, so the loader can count every block's particles, and check that
// they lie inside the domain, before allocating any of them: a scene that asks
// for a billion particles is refused instantly instead of exhausting memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ooze::scene_impl {

struct Point {
  double x = 0, y = 0;
};

// Points (x0 + k * spacing, y) for k in [0, count).
struct LatticeRow {
  double y = 0;
  double x0 = 0;
  int64_t count = 0;
};

struct Lattice {
  std::vector<LatticeRow> rows;
  // Total number of points. When enumerated is false the block holds more than
  // the budget it was built with, rows is empty, and count is exact (exact) or
  // an estimate (its area over spacing^2).
  double count = 0;
  bool enumerated = true;
  bool exact = true;
  // Bounding box of the points (meaningful when count > 0 and enumerated).
  Point min, max;
};

// Each builder lists rows only for a block of at most about budget points;
// a larger one is just counted (or estimated), without allocating.

// Points (min.x + (i + 0.5) s, min.y + (j + 0.5) s), i < floor((max.x - min.x) / s + 1e-4),
// likewise j.
Lattice rectangle_lattice(Point min, Point max, double spacing, double budget);
// Points center + (i s, j s) with (i s)^2 + (j s)^2 <= radius^2 (points on the
// circle itself are kept despite rounding).
Lattice circle_lattice(Point center, double radius, double spacing, double budget);
// The rectangle lattice of the polygon's bounding box, keeping the points inside
// the polygon by the even-odd rule.
Lattice polygon_lattice(const std::vector<Point>& vertices, double spacing, double budget);

// The most vertices a block polygon may have. polygon_problem tests every pair
// of edges, so this bounds it at 5e7 tests (a fraction of a second), where
// 100,000 vertices took 15 s; and filling costs rows times vertices.
constexpr std::size_t kMaxBlockVertices = 10000;

// Why vertices do not form a simple polygon, or "" when they do: repeated
// vertices, zero area, or edges that cross, touch or fold back.
std::string polygon_problem(const std::vector<Point>& vertices);

}  // namespace ooze::scene_impl
