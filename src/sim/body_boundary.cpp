// Boundary handling next to rigid bodies: the fluid sees the body's side of
// its neighbourhood as its own rest lattice continued into the body
// (docs/MODEL.md section 13).
//
// Without it, a particle next to a body has no neighbours inside the body, so
// its density is low and double density relaxation pulls it towards the body;
// the body then extracts it, and that momentum lifts floating bodies far above
// their Archimedes depth (submerged 0.16 instead of 0.3 for density 300). With
// it, a particle at distance d from a body's surface adds the kernel sums of
// the lattice rows that lie beyond the surface when the fluid's rows sit at
// s/2, 3s/2, ... from it (rows at d + s/2, d + 3s/2, ... from the particle) to
// its density and near-density, and gets the pressure displacement
// dt^2 (P_i B1(d) + P_near_i B2(d)) n, where B_k sums (1 - q)^k times the
// normal component over those rows (each pair counts half, as a fluid pair
// would). Every particle within h - s/2 of the surface has such rows within
// h, so every row the body cuts off is made whole, not only the first (a
// mirror of the lattice in the surface is the continuation for the first row
// only, and a pool with a body in it boiled beside the body's sides; MODEL.md
// section 4, item 10). The reaction to that displacement goes to the body: so
// the body feels the fluid's pressure, and buoyancy follows from it.
#include <algorithm>
#include <cmath>

#include "body_engine.hpp"
#include "world_state.hpp"

namespace ooze::detail {

void build_boundary_table(WorldState& s) {
  const float h = s.settings.h, sp = s.settings.spacing;
  BoundaryTable& t = s.boundary_table;
  const int n = BoundaryTable::kSize;
  t.step = h / (n - 1);
  const int reach = static_cast<int>(std::ceil(h / sp)) + 1;
  for (int k = 0; k < n; ++k) {
    const double d = k * t.step;
    double a2 = 0, a3 = 0, b1 = 0, b2 = 0;
    for (int j = 0; j <= reach; ++j) {
      const double y = d + (j + 0.5) * sp;  // the lattice rows beyond the surface
      for (int i = -reach; i <= reach; ++i) {
        const double x = i * sp, r = std::sqrt(x * x + y * y);
        if (r >= h || r <= 0) continue;
        const double a = 1 - r / h, normal = y / r;
        a2 += a * a;
        a3 += a * a * a;
        b1 += a * normal;
        b2 += a * a * normal;
      }
    }
    t.density[k] = static_cast<float>(a2);
    t.near_density[k] = static_cast<float>(a3);
    t.push[k] = static_cast<float>(b1);
    t.near_push[k] = static_cast<float>(b2);
  }
}

bool find_body_boundaries(WorldState& s) {
  const size_t n = s.n();
  if (s.bodies.empty() || !s.engine) {
    s.boundary_body.clear();  // the relaxation skips the boundary for empty arrays
    s.boundary_push_x.clear();
    s.boundary_push_y.clear();
    return false;
  }
  s.boundary_body.assign(n, -1);
  s.boundary_push_x.resize(n);
  s.boundary_push_y.resize(n);
  s.boundary_distance.resize(n);
  s.boundary_nx.resize(n);
  s.boundary_ny.resize(n);
  const float h = s.settings.h, r_c = s.collision_radius;
  const float boundary_reach = h - 0.5f * s.settings.spacing;
  const int nx = s.grid.nx();
  for (size_t k = 0; k < s.bodies.size(); ++k) {
    const b2Body* body = s.engine->body(k);
    const Vec2 pos{body->GetPosition().x, body->GetPosition().y};
    const float c = std::cos(body->GetAngle()), sn = std::sin(body->GetAngle());
    const BodyShape& shape = s.body_shapes[k];
    const float reach = shape.reach() + 2 * h;
    const uint32_t lo = s.grid.cell_of(pos.x - reach, pos.y - reach);
    const uint32_t hi = s.grid.cell_of(pos.x + reach, pos.y + reach);
    for (int row = static_cast<int>(lo) / nx; row <= static_cast<int>(hi) / nx; ++row)
      for (uint32_t i = s.grid.cell_begin(row * nx + lo % nx);
           i < s.grid.cell_end(row * nx + hi % nx); ++i) {
        const Vec2 r{s.p.x[i] - pos.x, s.p.y[i] - pos.y};
        const Vec2 local{c * r.x + sn * r.y, -sn * r.x + c * r.y};
        Vec2 nl;
        // Distance to the body's own surface (the shape is grown by r_c).
        const float d = std::max(0.0f, shape.distance(local, &nl) + r_c);
        if (d >= boundary_reach) continue;  // no lattice row beyond the surface within h
        if (s.boundary_body[i] >= 0 && s.boundary_distance[i] <= d) continue;
        s.boundary_body[i] = static_cast<int>(k);
        s.boundary_distance[i] = d;
        s.boundary_nx[i] = c * nl.x - sn * nl.y;
        s.boundary_ny[i] = sn * nl.x + c * nl.y;
      }
  }
  return true;
}

void apply_boundary_reactions(WorldState& s, float dt) {
  if (s.bodies.empty() || !s.engine) return;
  std::vector<b2Vec2> impulse(s.bodies.size(), b2Vec2(0, 0));
  std::vector<float> angular(s.bodies.size(), 0.0f);
  const float inv_dt = 1.0f / dt;
  for (size_t i = 0; i < s.n(); ++i) {
    const int k = s.boundary_body[i];
    if (k < 0) continue;
    const float mass = s.mc[s.p.material[i]].mass;
    const b2Vec2 j(-mass * s.boundary_push_x[i] * inv_dt, -mass * s.boundary_push_y[i] * inv_dt);
    const b2Vec2 center = s.engine->body(k)->GetWorldCenter();
    impulse[k] += j;
    angular[k] += (s.p.x[i] - center.x) * j.y - (s.p.y[i] - center.y) * j.x;
  }
  for (size_t k = 0; k < s.bodies.size(); ++k) {
    if (!s.bodies[k].def.dynamic) continue;
    s.engine->body(k)->ApplyLinearImpulseToCenter(impulse[k], true);
    s.engine->body(k)->ApplyAngularImpulse(angular[k], true);
  }
}

// What a particle's density counts besides other particles: the body's side
// of its neighbourhood as the lattice continued into the body (the table
// above), and the walls' mirror images when mirror_walls is on (section 7).
void add_boundary_density(const WorldState& s, size_t i, const float* x, const float* y, float* rho,
                          float* rho_near) {
  if (!s.boundary_body.empty() && s.boundary_body[i] >= 0) {
    const BoundaryTable& t = s.boundary_table;
    *rho += BoundaryTable::lookup(t.density, t.step, s.boundary_distance[i]);
    *rho_near += BoundaryTable::lookup(t.near_density, t.step, s.boundary_distance[i]);
  }
  if (s.settings.mirror_walls && near_a_wall(s.settings, x[i], y[i]))
    add_wall_images(s, i, x, y, rho, rho_near);
}

// What a particle is pushed by besides other particles: the body boundary's
// table (MODEL.md section 13), kept per particle for the body's reaction, and
// the walls' mirror images when mirror_walls is on (section 7). A net pull
// from the body is scaled by the material's attraction factor, as a pair's.
void add_boundary_displacement(WorldState& s, size_t i, const float* x, const float* y,
                               const float* pressure, const float* pressure_near, float dt2,
                               float* dx, float* dy) {
  if (!s.boundary_body.empty() && s.boundary_body[i] >= 0) {
    const BoundaryTable& t = s.boundary_table;
    const float dist = s.boundary_distance[i];
    const size_t mi = s.p.material[i];
    float d = dt2 * (pressure[i] * BoundaryTable::lookup(t.push, t.step, dist) +
                     pressure_near[i] * BoundaryTable::lookup(t.near_push, t.step, dist));
    d = d < 0 ? d * s.pair_attraction[mi * s.nmat() + mi] : d;
    s.boundary_push_x[i] = d * s.boundary_nx[i];
    s.boundary_push_y[i] = d * s.boundary_ny[i];
    *dx += s.boundary_push_x[i];
    *dy += s.boundary_push_y[i];
  }
  if (s.settings.mirror_walls && near_a_wall(s.settings, x[i], y[i])) {
    const Vec2 wall = wall_image_push(s, i, x, y, pressure, pressure_near, dt2);
    *dx += wall.x;
    *dy += wall.y;
  }
}

}  // namespace ooze::detail
