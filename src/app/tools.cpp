#include "app/tools.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ooze::app {

size_t emit_disc(World& world, Vec2 center, float radius, Vec2 velocity, int material) {
  const float s = world.settings().spacing, clear = 0.75f * s;
  std::vector<Vec2> nearby;
  const float reach = radius + s;
  for (size_t i = 0; i < world.particle_count(); ++i) {
    const float dx = world.x()[i] - center.x, dy = world.y()[i] - center.y;
    if (dx * dx + dy * dy < reach * reach) nearby.push_back({world.x()[i], world.y()[i]});
  }
  std::vector<ParticleInit> add;
  const int n = static_cast<int>(radius / s);
  const WorldSettings& set = world.settings();
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      const Vec2 p{center.x + i * s, center.y + j * s};
      if ((i * s) * (i * s) + (j * s) * (j * s) > radius * radius) continue;
      if (p.x < s * 0.5f || p.y < s * 0.5f || p.x > set.width - 0.5f * s ||
          p.y > set.height - 0.5f * s)
        continue;
      bool free = true;
      for (const Vec2 q : nearby)
        if ((q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) < clear * clear) {
          free = false;
          break;
        }
      if (free && world.body_at(p) < 0) add.push_back({p, velocity, material});
    }
  return world.add_particles(add);
}

UserForce push_force(Vec2 center, float brush_radius) {
  UserForce f;
  f.active = true;
  f.center = center;
  f.radius = 2.5f * brush_radius;
  f.strength = 300.0f;
  return f;
}

BodyGrab grab_at(const World& world, Vec2 point) {
  BodyGrab g;
  const int body = world.body_at(point);
  if (body < 0) return g;
  const BodyState& b = world.bodies()[static_cast<size_t>(body)];
  if (!b.def.dynamic) return g;  // a static body does not follow the mouse
  g.active = true;
  g.body = static_cast<size_t>(body);
  g.local_anchor = rotate(point - b.position, -b.angle);
  g.target = point;
  return g;
}

BodyDef dropped_body(bool circle, Vec2 at, float size, float density, Vec2 domain, size_t bodies,
                     std::string* problem) {
  BodyDef b;
  b.shape = circle ? BodyDef::Shape::kCircle : BodyDef::Shape::kBox;
  b.half_extents = {0.5f * size, 0.5f * size};
  b.radius = 0.5f * size;
  b.density = density;
  const float half = 0.5f * size + 0.01f;
  b.position = {std::clamp(at.x, half, std::max(half, domain.x - half)),
                std::clamp(at.y, half, std::max(half, domain.y - half))};
  b.name = (circle ? "circle" : "box") + std::to_string(bodies);
  *problem = body_problem(b);
  return b;
}

Vec2 drag_velocity(Vec2 from, Vec2 to, double seconds) {
  Vec2 v = (to - from) * static_cast<float>(1.0 / std::max(seconds, 1e-3));
  const float speed = std::sqrt(dot(v, v));
  if (speed > kMaxEmitSpeed) v = v * (kMaxEmitSpeed / speed);
  return v;
}

}  // namespace ooze::app
