#include "body_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include "ooze/portable_math.hpp"

namespace ooze::scene_impl {

namespace {

double cross(Point o, Point a, Point b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

double distance(Point a, Point b) {
  return std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y));
}

std::string short_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

}  // namespace

double twice_signed_area(const std::vector<Point>& v) {
  double area = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    area += cross({0, 0}, v[i], v[(i + 1) % v.size()]);
  return area;
}

std::string convex_polygon_problem(const std::vector<Point>& v) {
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = distance(v[i], v[j]);
      if (d >= kMinBodyFeature) continue;
      if (d == 0 && i == 0 && j == n - 1)
        return "the last vertex repeats the first; polygons close themselves";
      return "vertices " + std::to_string(i) + " and " + std::to_string(j) + " are " +
             short_number(d) + " m apart; a body's vertices must be at least " +
             short_number(kMinBodyFeature) + " m apart";
    }
  // Simple (no crossing or folding edges) and of non-zero area.
  if (std::string problem = polygon_problem(v); !problem.empty()) return problem;

  // Simple, and no vertex turns against the winding: convex.
  const double winding = twice_signed_area(v) > 0 ? 1.0 : -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point prev = v[(i + n - 1) % n], here = v[i], next = v[(i + 1) % n];
    // The sine of the turn at this vertex; a tolerance keeps straight
    // vertices written in decimals (not exact in binary) straight.
    const double turn =
        winding * cross(prev, here, next) / (distance(prev, here) * distance(here, next));
    if (turn < -1e-9)
      return "vertex " + std::to_string(i) + " is reflex (a body polygon must be convex)";
  }

  // Thickness: the least, over the edges, of the farthest vertex from the edge's line.
  double thickness = INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const Point a = v[i], b = v[(i + 1) % n];
    double farthest = 0;
    for (const Point& p : v)
      farthest = std::max(farthest, std::fabs(cross(a, b, p)) / distance(a, b));
    thickness = std::min(thickness, farthest);
  }
  if (thickness < kMinBodyFeature)
    return "the polygon is " + short_number(thickness) +
           " m thick at its thinnest; a body must be at least " + short_number(kMinBodyFeature) +
           " m across";
  return "";
}

std::vector<Point> counter_clockwise(std::vector<Point> v) {
  if (twice_signed_area(v) < 0 && v.size() > 1) std::reverse(v.begin() + 1, v.end());
  return v;
}

Extent placed_extent(const std::vector<Point>& local, Point position, double angle) {
  const double c = portable_cos(angle), s = portable_sin(angle);
  Extent e{{INFINITY, INFINITY}, {-INFINITY, -INFINITY}};
  for (const Point& p : local) {
    const Point q{position.x + c * p.x - s * p.y, position.y + s * p.x + c * p.y};
    e.min = {std::min(e.min.x, q.x), std::min(e.min.y, q.y)};
    e.max = {std::max(e.max.x, q.x), std::max(e.max.y, q.y)};
  }
  return e;
}

}  // namespace ooze::scene_impl
