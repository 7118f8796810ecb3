#include "body_shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ooze::detail {

std::vector<Vec2> body_polygon(const BodyDef& def) {
  if (def.shape == BodyDef::Shape::kBox) {
    const Vec2 e = def.half_extents;
    return {{-e.x, -e.y}, {e.x, -e.y}, {e.x, e.y}, {-e.x, e.y}};
  }
  return def.vertices;
}

BodyShape::BodyShape(const BodyDef& def, float margin) : margin_(margin) {
  if (def.shape == BodyDef::Shape::kCircle) {
    circle_ = true;
    radius_ = def.radius + margin;
    reach_ = radius_;
    return;
  }
  vertices_ = body_polygon(def);
  const size_t n = vertices_.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 e = vertices_[(i + 1) % n] - vertices_[i];
    normals_.push_back(normalized(Vec2{e.y, -e.x}));
    reach_ = std::max(reach_, length(vertices_[i]) + margin);
  }
}

bool BodyShape::row_extent(float y, float* x0, float* x1) const {
  if (circle_) {
    if (std::fabs(y) > radius_) return false;
    const float half = std::sqrt(radius_ * radius_ - y * y);
    *x0 = -half;
    *x1 = half;
    return true;
  }
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  const size_t n = vertices_.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = vertices_[i], b = vertices_[(i + 1) % n];
    if (std::min(a.y, b.y) > y + margin_ || std::max(a.y, b.y) < y - margin_) continue;
    // The edge's x over the band |y' - y| <= margin: its extent there.
    for (const float level : {y - margin_, y, y + margin_}) {
      if (a.y == b.y) {
        lo = std::min({lo, a.x, b.x});
        hi = std::max({hi, a.x, b.x});
        continue;
      }
      const float t = std::clamp((level - a.y) / (b.y - a.y), 0.0f, 1.0f);
      const float x = a.x + t * (b.x - a.x);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  if (!(lo <= hi)) return false;
  *x0 = lo - margin_;
  *x1 = hi + margin_;
  return true;
}

float BodyShape::perimeter() const {
  if (circle_) return 2 * 3.14159265f * radius_;
  float sum = 0;
  for (size_t i = 0; i < vertices_.size(); ++i)
    sum += length(vertices_[(i + 1) % vertices_.size()] - vertices_[i]);
  return sum;
}

// Polygon grown by a margin: a rounded polygon. Distance = distance to the
// polygon minus the margin.
float BodyShape::distance(Vec2 p, Vec2* normal) const {
  if (circle_) {
    const float len = length(p);
    *normal = len > 0 ? p * (1.0f / len) : Vec2{0, 1};
    return len - radius_;
  }
  const size_t n = vertices_.size();
  // Inside test and the face of least penetration.
  float best_face = -std::numeric_limits<float>::infinity();
  size_t face = 0;
  for (size_t i = 0; i < n; ++i) {
    const float d = dot(p - vertices_[i], normals_[i]);
    if (d > best_face) {
      best_face = d;
      face = i;
    }
  }
  if (best_face <= 0) {
    *normal = normals_[face];
    return best_face - margin_;
  }
  // Outside: the nearest point on the boundary.
  float best = std::numeric_limits<float>::infinity();
  Vec2 best_n{0, 1};
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = vertices_[i], b = vertices_[(i + 1) % n];
    const Vec2 ab = b - a;
    const float t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0f, 1.0f);
    const Vec2 d = p - (a + ab * t);
    const float len = length(d);
    if (len < best) {
      best = len;
      best_n = len > 0 ? d * (1.0f / len) : normals_[i];
    }
  }
  *normal = best_n;
  return best - margin_;
}

bool BodyShape::ray_entry(Vec2 a, Vec2 b, float* t_hit, Vec2* normal) const {
  Vec2 n;
  if (distance(a, &n) < 0) return false;  // starts inside: not an entry
  if (distance(b, &n) >= 0) {
    // Ends outside: it may still have passed through a thin part.
    if (circle_) return false;
  }
  const Vec2 d = b - a;
  if (circle_) {
    const float qa = dot(d, d), qb = 2 * dot(a, d), qc = dot(a, a) - radius_ * radius_;
    const float disc = qb * qb - 4 * qa * qc;
    if (qa <= 0 || disc < 0) return false;
    const float t = (-qb - std::sqrt(disc)) / (2 * qa);
    if (t < 0 || t > 1) return false;
    *t_hit = t;
    *normal = normalized(a + d * t);
    return true;
  }
  // Polygon grown by the margin, approximated by its faces moved out by the margin
  // (exact on the faces, slightly generous at the corners): clip against half planes.
  float t_enter = 0, t_exit = 1;
  int enter_face = -1;
  for (size_t i = 0; i < vertices_.size(); ++i) {
    const float num = margin_ - dot(a - vertices_[i], normals_[i]);  // >= 0 inside this slab
    const float den = dot(d, normals_[i]);
    if (std::fabs(den) < 1e-12f) {
      if (num < 0) return false;  // parallel and outside
      continue;
    }
    const float t = num / den;
    if (den < 0) {  // entering this half plane
      if (t > t_enter) {
        t_enter = t;
        enter_face = static_cast<int>(i);
      }
    } else {
      t_exit = std::min(t_exit, t);
    }
    if (t_enter > t_exit) return false;
  }
  if (enter_face < 0) return false;
  *t_hit = t_enter;
  *normal = normals_[enter_face];
  return true;
}

}  // namespace ooze::detail
