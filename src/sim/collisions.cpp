// Collisions with the domain walls and static obstacles (Clavet et al. 2005,
// section 6): the collision impulse with wet friction (eq. 9-11), extraction of
// particles still inside, and stickiness (section 6.2).
//
// In the position-based step a velocity change dv is applied as x += dt dv.
// A particle that crossed an obstacle's surface during the substep (found by a
// ray cast from x_prev, so no particle tunnels through a thin wall however fast
// it moves) is put back on the tangent plane at the entry point.
#include <algorithm>
#include <cmath>

#include "pair_kernels.hpp"
#include "simd.hpp"
#include "world_state.hpp"

namespace ooze::detail {
namespace OOZE_ISA {

namespace {
constexpr size_t kGrain = 4096;

// Collision impulse, eq. 9-11: the relative velocity vbar = v_i - v_surface (a
// static surface here) splits into vbar_n = (vbar . n) n and vbar_t = vbar - vbar_n;
// the impulse removes all of the inward normal part and the fraction mu of the
// tangential part (mu = 0 slip, 1 no slip).
inline void apply_collision_impulse(Vec2& x, Vec2 prev, Vec2 n, float mu, float dt) {
  const Vec2 v = (x - prev) * (1.0f / dt);
  const float vn = dot(v, n);
  if (vn >= 0) return;  // already leaving the surface
  const Vec2 v_normal = n * vn;
  const Vec2 v_tangent = v - v_normal;
  const Vec2 impulse = v_normal + mu * v_tangent;
  x -= impulse * dt;
}

// Stickiness, section 6.2: I_stick = -dt k_stick d (1 - d / d_stick) n for a
// particle at distance d < d_stick from the surface.
inline void apply_stickiness(Vec2& x, Vec2 n, float d, float k_stick, float d_stick, float dt) {
  if (k_stick <= 0 || d >= d_stick || d < 0) return;
  const float impulse = -dt * k_stick * d * (1.0f - d / d_stick);
  x += n * (impulse * dt);
}

// Ray from a to b against a grown box: entry parameter in [0, 1] and normal.
bool ray_box(const ObstacleShape& s, Vec2 a, Vec2 b, float* t_hit, Vec2* normal) {
  const Vec2 axis_y{-s.axis.y, s.axis.x};
  const Vec2 ra = a - s.center, rb = b - s.center;
  const Vec2 la{dot(ra, s.axis), dot(ra, axis_y)};
  const Vec2 d{dot(rb, s.axis) - la.x, dot(rb, axis_y) - la.y};
  float t_enter = 0, t_exit = 1;
  int enter_axis = -1;
  float enter_sign = 0;
  const float pos[2] = {la.x, la.y}, dir[2] = {d.x, d.y}, half[2] = {s.half.x, s.half.y};
  for (int k = 0; k < 2; ++k) {
    if (std::fabs(dir[k]) < 1e-12f) {
      if (pos[k] < -half[k] || pos[k] > half[k]) return false;
      continue;
    }
    float t0 = (-half[k] - pos[k]) / dir[k], t1 = (half[k] - pos[k]) / dir[k];
    float sign = -1;  // entering through the negative face
    if (t0 > t1) {
      std::swap(t0, t1);
      sign = 1;
    }
    if (t0 > t_enter) {
      t_enter = t0;
      enter_axis = k;
      enter_sign = sign;
    }
    t_exit = std::min(t_exit, t1);
    if (t_enter > t_exit) return false;
  }
  if (enter_axis < 0) return false;  // a starts inside
  *t_hit = t_enter;
  *normal = enter_axis == 0 ? s.axis * enter_sign : axis_y * enter_sign;
  return true;
}

bool ray_circle(const ObstacleShape& s, Vec2 a, Vec2 b, float* t_hit, Vec2* normal) {
  const Vec2 d = b - a, f = a - s.center;
  const float qa = dot(d, d), qb = 2 * dot(f, d), qc = dot(f, f) - s.radius * s.radius;
  if (qc <= 0 || qa <= 0) return false;  // starts inside, or does not move
  const float disc = qb * qb - 4 * qa * qc;
  if (disc < 0) return false;
  const float t = (-qb - std::sqrt(disc)) / (2 * qa);
  if (t < 0 || t > 1) return false;
  *t_hit = t;
  *normal = normalized(a + d * t - s.center);
  return true;
}

// Signed distance from p to an obstacle shape (negative inside) and the outward normal.
float obstacle_distance(const ObstacleShape& s, Vec2 p, Vec2* normal) {
  const Vec2 r = p - s.center;
  if (s.is_circle) {
    const float len = length(r);
    *normal = len > 0 ? r * (1.0f / len) : Vec2{0, 1};
    return len - s.radius;
  }
  const Vec2 axis_y{-s.axis.y, s.axis.x};
  const Vec2 local{dot(r, s.axis), dot(r, axis_y)};
  const Vec2 q{std::fabs(local.x) - s.half.x, std::fabs(local.y) - s.half.y};
  const float sx = local.x < 0 ? -1.0f : 1.0f, sy = local.y < 0 ? -1.0f : 1.0f;
  if (q.x > 0 || q.y > 0) {
    const Vec2 out{std::max(q.x, 0.0f) * sx, std::max(q.y, 0.0f) * sy};
    const float len = length(out);
    const Vec2 local_n = out * (1.0f / len);
    *normal = s.axis * local_n.x + axis_y * local_n.y;
    return len;
  }
  // Inside: leave through the nearest face.
  *normal = q.x > q.y ? s.axis * sx : axis_y * sy;
  return std::max(q.x, q.y);
}

}  // namespace

void resolve_collisions(Particles& p, PositionCorrections& corrections, const WorldSettings& set,
                        const DerivedConstants& derived, ThreadPool& pool, float dt) {
  const float r_c = derived.collision_radius;
  const float lo_x = r_c, hi_x = set.width - r_c, lo_y = r_c, hi_y = set.height - r_c;
  const std::vector<MaterialConstants>& mc = derived.mc;
  const std::vector<ObstacleShape>& shapes = derived.shapes;
  std::vector<float> material_mu(mc.size()), shape_mu(shapes.size());
  for (size_t m = 0; m < mc.size(); ++m)
    material_mu[m] = friction_per_substep(mc[m].friction, dt);
  for (size_t k = 0; k < shapes.size(); ++k)
    shape_mu[k] = shapes[k].friction >= 0 ? friction_per_substep(shapes[k].friction, dt) : -1;
  const float wall_mu =
      set.wall_friction >= 0 ? friction_per_substep(set.wall_friction, dt) : -1.0f;
  auto resolve = [&](size_t i) {
    const MaterialConstants& m = mc[p.material[i]];
    const float mu_material = material_mu[p.material[i]];
    const Vec2 prev{p.px[i], p.py[i]};
    Vec2 x{p.x[i], p.y[i]};

    for (size_t k = 0; k < shapes.size(); ++k) {
      const ObstacleShape& shape = shapes[k];
      const float mu = shape_mu[k] >= 0 ? shape_mu[k] : mu_material;
      const float k_stick = shape.stickiness >= 0 ? shape.stickiness : m.stickiness;
      Vec2 n;
      float t;
      const bool hit =
          shape.is_circle ? ray_circle(shape, prev, x, &t, &n) : ray_box(shape, prev, x, &t, &n);
      if (hit) {
        // Entered during this substep: back onto the tangent plane at the entry point.
        const Vec2 entry = prev + (x - prev) * t;
        x += n * std::max(0.0f, dot(entry - x, n));
        apply_collision_impulse(x, prev, n, mu, dt);
      }
      float d = obstacle_distance(shape, x, &n);
      if (d < 0) {
        if (!hit) apply_collision_impulse(x, prev, n, mu, dt);
        d = obstacle_distance(shape, x, &n);
        if (d < 0) x += n * (-d);  // extract (Alg. 6 line 15)
        d = 0;
      }
      apply_stickiness(x, n, d, k_stick, m.stick_distance, dt);
    }

    // Domain walls: four half planes.
    const float mu = wall_mu >= 0 ? wall_mu : mu_material;
    const float k_stick = set.wall_stickiness >= 0 ? set.wall_stickiness : m.stickiness;
    if (x.x < lo_x) {
      apply_collision_impulse(x, prev, {1, 0}, mu, dt);
      x.x = std::max(x.x, lo_x);
    } else if (x.x > hi_x) {
      apply_collision_impulse(x, prev, {-1, 0}, mu, dt);
      x.x = std::min(x.x, hi_x);
    }
    if (x.y < lo_y) {
      apply_collision_impulse(x, prev, {0, 1}, mu, dt);
      x.y = std::max(x.y, lo_y);
    } else if (x.y > hi_y) {
      apply_collision_impulse(x, prev, {0, -1}, mu, dt);
      x.y = std::min(x.y, hi_y);
    }
    // The friction step may not push a particle back out of the domain.
    x.x = std::clamp(x.x, lo_x, hi_x);
    x.y = std::clamp(x.y, lo_y, hi_y);
    if (k_stick > 0) {
      apply_stickiness(x, {1, 0}, x.x - lo_x, k_stick, m.stick_distance, dt);
      apply_stickiness(x, {-1, 0}, hi_x - x.x, k_stick, m.stick_distance, dt);
      apply_stickiness(x, {0, 1}, x.y - lo_y, k_stick, m.stick_distance, dt);
      apply_stickiness(x, {0, -1}, hi_y - x.y, k_stick, m.stick_distance, dt);
    }
    corrections.corr_x[i] += x.x - p.x[i];
    corrections.corr_y[i] += x.y - p.y[i];
    p.x[i] = x.x;
    p.y[i] = x.y;
  };
  // Without obstacles, a particle farther than any stickiness range from the
  // walls is left as it is: eight such particles at a time are skipped after a
  // vector test (most of a tank's particles; the scalar path cost 4% of a
  // water substep).
  float margin = 0;  // the widest stickiness range that acts on the walls
  for (const MaterialConstants& m : mc) {
    const float k_stick = set.wall_stickiness >= 0 ? set.wall_stickiness : m.stickiness;
    if (k_stick > 0) margin = std::max(margin, m.stick_distance);
  }
  const bool walls_only = shapes.empty();
  const simd::vfloat free_lo_x = simd::splat(lo_x + margin), free_hi_x = simd::splat(hi_x - margin);
  const simd::vfloat free_lo_y = simd::splat(lo_y + margin), free_hi_y = simd::splat(hi_y - margin);
  pool.parallel_for(0, p.size(), kGrain, [&](size_t begin, size_t end) {
    size_t i = begin;
    if (walls_only) {
      for (; i + simd::kLanes <= end; i += simd::kLanes) {
        const simd::vfloat x = simd::load(p.x.data() + i), y = simd::load(p.y.data() + i);
        // Not "outside": a NaN is not free either, and goes the scalar way.
        const simd::vint free =
            (x >= free_lo_x) & (x <= free_hi_x) & (y >= free_lo_y) & (y <= free_hi_y);
        if (simd::mask_bits(free) == (1u << simd::kLanes) - 1) continue;
        for (size_t k = i; k < i + simd::kLanes; ++k)
          resolve(k);
      }
    }
    for (; i < end; ++i)
      resolve(i);
  });
}

}  // namespace OOZE_ISA
}  // namespace ooze::detail
