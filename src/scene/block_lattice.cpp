#include "block_lattice.hpp"

#include <algorithm>
#include <cmath>

namespace ooze::scene_impl {

namespace {

// A polygon taller than this many rows is not enumerated whatever its area.
constexpr double kMaxRows = 1e7;

// Whether an estimated count is clearly beyond the budget (estimates of curved
// shapes are off by about their perimeter, so leave a generous margin).
bool over_budget(double estimate, double budget) {
  return estimate > 2 * budget + 1000;
}

// floor(extent / s + 1e-4), at least 0: the points of a half-spaced lattice
// that fit in the extent, forgiving rounding when the extent is a multiple of s.
double cells(double extent, double spacing) {
  return std::max(0.0, std::floor(extent / spacing + 1e-4));
}

void finish_bounds(Lattice& lattice, double spacing) {
  bool first = true;
  double total = 0;
  for (const LatticeRow& row : lattice.rows) {
    if (row.count <= 0) continue;
    total += static_cast<double>(row.count);
    const double x1 = row.x0 + static_cast<double>(row.count - 1) * spacing;
    if (first) {
      lattice.min = {row.x0, row.y};
      lattice.max = {x1, row.y};
      first = false;
    } else {
      lattice.min = {std::min(lattice.min.x, row.x0), std::min(lattice.min.y, row.y)};
      lattice.max = {std::max(lattice.max.x, x1), std::max(lattice.max.y, row.y)};
    }
  }
  lattice.count = total;
}

double orientation(Point a, Point b, Point c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool on_segment(Point a, Point b, Point p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Whether closed segments ab and cd share a point.
bool segments_meet(Point a, Point b, Point c, Point d) {
  const double o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const double o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

}  // namespace

Lattice rectangle_lattice(Point min, Point max, double spacing, double budget) {
  Lattice lattice;
  const double nx = cells(max.x - min.x, spacing), ny = cells(max.y - min.y, spacing);
  if (nx == 0 || ny == 0) return lattice;
  if (nx * ny > budget) {
    lattice.enumerated = false;
    lattice.count = nx * ny;
    return lattice;
  }
  lattice.rows.reserve(static_cast<std::size_t>(ny));
  for (int64_t j = 0; j < static_cast<int64_t>(ny); ++j)
    lattice.rows.push_back({min.y + (static_cast<double>(j) + 0.5) * spacing, min.x + 0.5 * spacing,
                            static_cast<int64_t>(nx)});
  finish_bounds(lattice, spacing);
  return lattice;
}

Lattice circle_lattice(Point center, double radius, double spacing, double budget) {
  Lattice lattice;
  const double q = radius / spacing;
  if (over_budget(3.14159265358979 * q * q, budget)) {
    lattice.enumerated = false;
    lattice.exact = false;
    lattice.count = 3.14159265358979 * q * q;
    return lattice;
  }
  const double limit = q * q * (1 + 1e-9) + 1e-9;  // i^2 + j^2 <= limit
  const double n = std::floor(std::sqrt(limit));
  const int64_t reach = static_cast<int64_t>(n);
  for (int64_t j = -reach; j <= reach; ++j) {
    const double left = limit - static_cast<double>(j * j);
    if (left < 0) continue;
    int64_t m = static_cast<int64_t>(std::floor(std::sqrt(left)));
    while (static_cast<double>((m + 1) * (m + 1)) <= left)
      ++m;
    while (m > 0 && static_cast<double>(m * m) > left)
      --m;
    lattice.rows.push_back({center.y + static_cast<double>(j) * spacing,
                            center.x - static_cast<double>(m) * spacing, 2 * m + 1});
  }
  finish_bounds(lattice, spacing);
  return lattice;
}

Lattice polygon_lattice(const std::vector<Point>& vertices, double spacing, double budget) {
  Lattice lattice;
  if (vertices.size() < 3) return lattice;
  Point lo = vertices[0], hi = vertices[0];
  for (const Point& v : vertices) {
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)};
    hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
  }
  const double nx = cells(hi.x - lo.x, spacing), ny = cells(hi.y - lo.y, spacing);
  if (nx == 0 || ny == 0) return lattice;
  double area = 0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Point a = vertices[i], b = vertices[(i + 1) % vertices.size()];
    area += a.x * b.y - b.x * a.y;
  }
  const double estimate = std::fabs(area) / 2 / (spacing * spacing);
  if (ny > kMaxRows || over_budget(estimate, budget)) {
    lattice.enumerated = false;
    lattice.exact = false;
    lattice.count = estimate;
    return lattice;
  }
  std::vector<double> crossings;
  for (int64_t j = 0; j < static_cast<int64_t>(ny); ++j) {
    const double y = lo.y + (static_cast<double>(j) + 0.5) * spacing;
    // Even-odd rule: a point is inside when an odd number of edges cross the
    // horizontal ray to its right, i.e. between the 2k-th and (2k+1)-th crossing.
    crossings.clear();
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const Point a = vertices[i], b = vertices[(i + 1) % vertices.size()];
      if ((a.y > y) != (b.y > y)) crossings.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
    }
    std::sort(crossings.begin(), crossings.end());
    for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
      // Points lo.x + (i + 0.5) s with crossings[k] <= x < crossings[k + 1].
      const double first = std::ceil((crossings[k] - lo.x) / spacing - 0.5);
      const double end = std::ceil((crossings[k + 1] - lo.x) / spacing - 0.5);
      const int64_t i0 = static_cast<int64_t>(std::max(0.0, first));
      const int64_t i1 = static_cast<int64_t>(std::min(nx, end));
      if (i1 > i0)
        lattice.rows.push_back({y, lo.x + (static_cast<double>(i0) + 0.5) * spacing, i1 - i0});
    }
  }
  finish_bounds(lattice, spacing);
  return lattice;
}

std::string polygon_problem(const std::vector<Point>& v) {
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t next = (i + 1) % n;
    if (v[i].x == v[next].x && v[i].y == v[next].y)
      return next == 0 ? "the last vertex repeats the first; polygons close themselves"
                       : "vertices " + std::to_string(i) + " and " + std::to_string(next) +
                             " are the same point";
  }
  double area = 0;
  for (std::size_t i = 0; i < n; ++i)
    area += orientation({0, 0}, v[i], v[(i + 1) % n]);
  if (area == 0) return "the polygon has zero area";
  // Edge i runs from vertex i to vertex i + 1.
  for (std::size_t i = 0; i < n; ++i) {
    const Point a = v[i], b = v[(i + 1) % n];
    // The next edge must not fold back along this one.
    const Point c = v[(i + 2) % n];
    if (orientation(a, b, c) == 0 && (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y) < 0)
      return "edges " + std::to_string(i) + " and " + std::to_string((i + 1) % n) +
             " fold back on each other";
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through vertex 0
      if (segments_meet(a, b, v[j], v[(j + 1) % n]))
        return "edges " + std::to_string(i) + " and " + std::to_string(j) +
               " cross (the polygon must be simple)";
    }
  }
  return "";
}

}  // namespace ooze::scene_impl
