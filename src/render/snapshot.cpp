#include "render/snapshot.hpp"

#include <cmath>
#include <unordered_map>

#include "ooze/stats.hpp"
#include "ooze/world.hpp"

namespace ooze::render {

namespace {

constexpr int kCircleSegments = 40;

ShapeOutline box_outline(Vec2 center, Vec2 half, float angle) {
  ShapeOutline o;
  o.center = center;
  for (const Vec2 c :
       {Vec2{-half.x, -half.y}, Vec2{half.x, -half.y}, Vec2{half.x, half.y}, Vec2{-half.x, half.y}})
    o.points.push_back(center + rotate(c, angle));
  o.marker = center + rotate(Vec2{half.x, 0}, angle);
  return o;
}

ShapeOutline circle_outline(Vec2 center, float radius, float angle) {
  ShapeOutline o;
  o.center = center;
  for (int k = 0; k < kCircleSegments; ++k) {
    const float a = angle + 2.0f * static_cast<float>(M_PI) * k / kCircleSegments;
    o.points.push_back(center + Vec2{radius * std::cos(a), radius * std::sin(a)});
  }
  o.marker = o.points[0];
  return o;
}

}  // namespace

std::vector<Vec2> spring_end_points(const World& world) {
  std::vector<Vec2> ends;
  if (world.spring_count() == 0) return ends;
  const size_t n = world.particle_count();
  std::unordered_map<uint32_t, uint32_t> index_of;
  index_of.reserve(n);
  for (size_t i = 0; i < n; ++i)
    index_of[world.id()[i]] = static_cast<uint32_t>(i);
  for (const auto& spring : world.springs()) {
    const auto a = index_of.find(spring.a), b = index_of.find(spring.b);
    if (a == index_of.end() || b == index_of.end()) continue;
    ends.push_back({world.x()[a->second], world.y()[a->second]});
    ends.push_back({world.x()[b->second], world.y()[b->second]});
  }
  return ends;
}

std::vector<ShapeOutline> body_outlines(const World& world) {
  std::vector<ShapeOutline> outlines;
  for (const BodyState& b : world.bodies()) {
    ShapeOutline o;
    switch (b.def.shape) {
      case BodyDef::Shape::kBox:
        o = box_outline(b.position, b.def.half_extents, b.angle);
        break;
      case BodyDef::Shape::kCircle:
        o = circle_outline(b.position, b.def.radius, b.angle);
        break;
      case BodyDef::Shape::kPolygon:
        o.center = b.position;
        for (const Vec2 v : b.def.vertices)
          o.points.push_back(b.position + rotate(v, b.angle));
        o.marker = o.points.empty() ? b.position : o.points[0];
        break;
    }
    o.dynamic = b.def.dynamic;
    outlines.push_back(std::move(o));
  }
  return outlines;
}

void take_snapshot(const World& world, const SnapshotOptions& options, Snapshot* out) {
  Snapshot& s = *out;
  const WorldSettings& set = world.settings();
  s.width = set.width;
  s.height = set.height;
  s.h = set.h;
  s.spacing = set.spacing;
  s.time = world.time();
  const size_t n = world.particle_count();
  s.x.assign(world.x(), world.x() + n);
  s.y.assign(world.y(), world.y() + n);
  s.vx.assign(world.vx(), world.vx() + n);
  s.vy.assign(world.vy(), world.vy() + n);
  s.material.assign(world.material_index(), world.material_index() + n);
  s.material_colors.clear();
  s.material_names.clear();
  for (const Material& m : world.materials()) {
    s.material_colors.push_back({m.color.r, m.color.g, m.color.b});
    s.material_names.push_back(m.name);
  }
  s.density_ratio.clear();
  if (options.densities) {
    s.density_ratio = kernel_densities(world);
    const float rho0 = world.rest_kernel_density();
    for (float& d : s.density_ratio)
      d /= rho0;
  }
  s.spring_ends.clear();
  if (options.springs) s.spring_ends = spring_end_points(world);
  s.bodies = body_outlines(world);
  s.obstacles.clear();
  for (const Obstacle& ob : world.obstacles()) {
    ShapeOutline o;
    switch (ob.shape) {
      case Obstacle::Shape::kBox:
        o = box_outline(ob.center, ob.half_extents, ob.angle);
        break;
      case Obstacle::Shape::kCircle:
        o = circle_outline(ob.center, ob.radius, 0);
        break;
      case Obstacle::Shape::kSegment: {
        const Vec2 d = ob.b - ob.a;
        const float len = std::sqrt(dot(d, d));
        const float angle = std::atan2(d.y, d.x);
        o = box_outline(0.5f * (ob.a + ob.b), {0.5f * len, 0.5f * ob.thickness}, angle);
        break;
      }
    }
    o.dynamic = false;
    s.obstacles.push_back(std::move(o));
  }
}

}  // namespace ooze::render
