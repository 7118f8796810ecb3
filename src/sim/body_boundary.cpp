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
#include "ooze/portable_math.hpp"
#include "world_state.hpp"

namespace ooze::detail {

void build_boundary_table(const WorldSettings& set, BoundaryTable& t) {
  const float h = set.h, sp = set.spacing;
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

bool find_body_boundaries(const NeighbourPassInputs& in, const BodyEngine* engine,
                          BodyBoundary& out) {
  const size_t n = in.n();
  out.uses_ghosts = false;
  if (engine == nullptr || engine->size() == 0) {
    out.body.clear();  // the relaxation skips the boundary for empty arrays
    out.push_x.clear();
    out.push_y.clear();
    return false;
  }
  if (in.settings.relaxation.body_boundary == BodyBoundaryModel::kGhosts) {
    out.body.clear();
    out.uses_ghosts = true;
    find_body_ghosts(in, *engine, out.ghosts);
    return true;
  }
  out.body.assign(n, -1);
  out.push_x.resize(n);
  out.push_y.resize(n);
  out.distance.resize(n);
  out.nx.resize(n);
  out.ny.resize(n);
  const float h = in.settings.h, r_c = in.derived.collision_radius;
  const float boundary_reach = h - 0.5f * in.settings.spacing;
  const NeighbourGrid& grid = in.grid;
  const int nx = grid.nx();
  for (size_t k = 0; k < engine->size(); ++k) {
    const b2Body* body = engine->body(k);
    const Vec2 pos{body->GetPosition().x, body->GetPosition().y};
    const float c = portable_cos(body->GetAngle()), sn = portable_sin(body->GetAngle());
    const BodyShape& shape = in.derived.body_shapes[k];
    const float reach = shape.reach() + 2 * h;
    const uint32_t lo = grid.cell_of(pos.x - reach, pos.y - reach);
    const uint32_t hi = grid.cell_of(pos.x + reach, pos.y + reach);
    for (int row = static_cast<int>(lo) / nx; row <= static_cast<int>(hi) / nx; ++row)
      for (uint32_t i = grid.cell_begin(row * nx + lo % nx); i < grid.cell_end(row * nx + hi % nx);
           ++i) {
        const Vec2 r{in.p.x[i] - pos.x, in.p.y[i] - pos.y};
        const Vec2 local{c * r.x + sn * r.y, -sn * r.x + c * r.y};
        Vec2 nl;
        // Distance to the body's own surface (the shape is grown by r_c).
        const float d = std::max(0.0f, shape.distance(local, &nl) + r_c);
        if (d >= boundary_reach) continue;  // no lattice row beyond the surface within h
        if (out.body[i] >= 0 && out.distance[i] <= d) continue;
        out.body[i] = static_cast<int>(k);
        out.distance[i] = d;
        out.nx[i] = c * nl.x - sn * nl.y;
        out.ny[i] = sn * nl.x + c * nl.y;
      }
  }
  return true;
}

void apply_boundary_reactions(const Particles& p, const DerivedConstants& derived,
                              const BodyBoundary& boundary, const std::vector<BodyState>& bodies,
                              BodyEngine& engine, float dt) {
  if (bodies.empty() || boundary.empty()) return;
  if (boundary.uses_ghosts) return apply_ghost_reactions(boundary.ghosts, bodies, engine);
  BodyImpulses impulses(bodies.size());
  const float inv_dt = 1.0f / dt;
  for (size_t i = 0; i < p.size(); ++i) {
    const int k = boundary.body[i];
    if (k < 0) continue;
    const float mass = derived.mc[p.material[i]].mass;
    impulses.add(engine, static_cast<size_t>(k), p.x[i], p.y[i],
                 b2Vec2(-mass * boundary.push_x[i] * inv_dt, -mass * boundary.push_y[i] * inv_dt));
  }
  impulses.apply(bodies, engine);
}

// What a particle's density counts from a body near it: the body's side of
// its neighbourhood as the lattice continued into the body (the table above).
void add_body_boundary_density(const NeighbourPassInputs& in, const BodyBoundary& boundary,
                               size_t i, float* rho, float* rho_near) {
  if (boundary.uses_ghosts) return add_ghost_density(in, boundary.ghosts, i, rho, rho_near);
  if (boundary.empty() || boundary.body[i] < 0) return;
  const BoundaryTable& t = in.derived.boundary_table;
  *rho += BoundaryTable::lookup(t.density, t.step, boundary.distance[i]);
  *rho_near += BoundaryTable::lookup(t.near_density, t.step, boundary.distance[i]);
}

// What a particle's density counts besides other particles: the body's side
// of its neighbourhood, and the walls' mirror images when mirror_walls is on
// (section 7).
void add_boundary_density(const NeighbourPassInputs& in, const BodyBoundary& boundary, size_t i,
                          const float* x, const float* y, float* rho, float* rho_near) {
  add_body_boundary_density(in, boundary, i, rho, rho_near);
  if (in.settings.mirror_walls && near_a_wall(in.settings, x[i], y[i]))
    add_wall_images(in, i, x, y, rho, rho_near);
}

// What a particle is pushed by from a body near it: the body boundary's
// table (MODEL.md section 13), kept per particle for the body's reaction. A
// net pull from the body is scaled by the material's attraction factor, as a
// pair's.
void add_body_boundary_displacement(const NeighbourPassInputs& in, BodyBoundary& boundary, size_t i,
                                    const PassPressureArrays& pressures, float dt2, float* dx,
                                    float* dy) {
  if (boundary.uses_ghosts) {
    const Vec2 push = ghost_displacement(in, boundary.ghosts, i, pressures, dt2);
    *dx += push.x;
    *dy += push.y;
    return;
  }
  if (boundary.empty() || boundary.body[i] < 0) return;
  const BoundaryTable& t = in.derived.boundary_table;
  const float dist = boundary.distance[i];
  const size_t mi = in.p.material[i];
  float d = dt2 * (pressures.pressure[i] * BoundaryTable::lookup(t.push, t.step, dist) +
                   pressures.pressure_near[i] * BoundaryTable::lookup(t.near_push, t.step, dist));
  d = d < 0 ? d * in.derived.pair_attraction[mi * in.nmat() + mi] : d;
  boundary.push_x[i] = d * boundary.nx[i];
  boundary.push_y[i] = d * boundary.ny[i];
  *dx += boundary.push_x[i];
  *dy += boundary.push_y[i];
}

// What a particle is pushed by besides other particles: the body boundary,
// and then the walls' mirror images when mirror_walls is on (section 7).
void add_boundary_displacement(const NeighbourPassInputs& in, BodyBoundary& boundary, size_t i,
                               const float* x, const float* y, const PassPressureArrays& pressures,
                               float dt2, float* dx, float* dy) {
  add_body_boundary_displacement(in, boundary, i, pressures, dt2, dx, dy);
  if (in.settings.mirror_walls && near_a_wall(in.settings, x[i], y[i])) {
    const Vec2 wall = wall_image_push(in, i, x, y, pressures, dt2);
    *dx += wall.x;
    *dy += wall.y;
  }
}

}  // namespace ooze::detail
