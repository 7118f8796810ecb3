// The geometry of a rigid body in its own frame, for particle contacts:
// a convex polygon (boxes are four-vertex polygons) or a circle, grown by the
// particle collision radius. Signed distance, outward normal, and a ray cast
// so that a particle that crossed the surface is put back on the side it came from.
#pragma once

#include <vector>

#include "ooze/vec2.hpp"
#include "ooze/world_config.hpp"

namespace ooze::detail {

class BodyShape {
 public:
  BodyShape() = default;
  // The body's shape grown by margin (m).
  BodyShape(const BodyDef& def, float margin);

  // Signed distance from a local point (negative inside) and the outward normal.
  float distance(Vec2 p, Vec2* normal) const;
  // The first crossing of the surface by the segment a -> b (local), entering
  // from outside: its parameter in [0, 1] and the outward normal there.
  bool ray_entry(Vec2 a, Vec2 b, float* t, Vec2* normal) const;
  // Furthest extent from the body origin (for bounds).
  float reach() const { return reach_; }
  // The x interval [x0, x1] that holds the shape's points at height y (local):
  // false where the line misses it. Exact for a circle and a polygon without
  // margin, and a superset with one.
  bool row_extent(float y, float* x0, float* x1) const;
  // The length of the outline (without the margin's rounding).
  float perimeter() const;
  // Local vertices (polygon) or none (circle).
  const std::vector<Vec2>& vertices() const { return vertices_; }
  bool is_circle() const { return circle_; }
  float radius() const { return radius_; }

 private:
  bool circle_ = false;
  float radius_ = 0;            // circle radius incl. margin
  float margin_ = 0;            // polygon: a rounded polygon of this radius
  std::vector<Vec2> vertices_;  // polygon, counter-clockwise, without the margin
  std::vector<Vec2> normals_;   // outward edge normals
  float reach_ = 0;
};

// The vertices of a body's polygon (a box gives its four corners), counter-clockwise.
std::vector<Vec2> body_polygon(const BodyDef& def);

}  // namespace ooze::detail
