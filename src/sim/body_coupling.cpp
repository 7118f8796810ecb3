// Particle-body interaction, Clavet et al. 2005 Algorithm 6 and sections
// 6.1-6.2, on Box2D (docs/ARCHITECTURE.md section 2, docs/MODEL.md section 13).
//
// Each substep, Box2D first advances the bodies (gravity, the impulses the
// particles gave them in the previous substep, body-body and wall contacts).
// Then every particle that touches a body at its new pose, or that crossed its
// surface during the substep (seen in the body's own frame, so a moving body
// cannot sweep over a particle unnoticed), gets the collision impulse with wet
// friction (eq. 9-11; relative to the body's velocity at that point), is
// extracted onto the surface, and within d_stick is pulled by stickiness. The
// body is treated as infinitely heavy for these corrections (Alg. 6 line 14);
// the particles' momentum change, m_i dx_i / dt, goes to the body as an
// impulse at the contact point, which Box2D integrates in the next substep. So
// momentum passes both ways and is conserved, and buoyancy comes from the
// fluid's own pressure pushing particles against the body.
#include <algorithm>
#include <cmath>

#include "body_engine.hpp"
#include "ooze/portable_math.hpp"
#include "world_state.hpp"

namespace ooze::detail {

namespace {

struct Pose {
  Vec2 position;
  Vec2 cosine_sine;  // rotation
};
Pose pose_of(const b2Body* body) {
  return {{body->GetPosition().x, body->GetPosition().y},
          {portable_cos(body->GetAngle()), portable_sin(body->GetAngle())}};
}
Vec2 to_local(const Pose& q, Vec2 p) {
  const Vec2 r = p - q.position;
  return {q.cosine_sine.x * r.x + q.cosine_sine.y * r.y,
          -q.cosine_sine.y * r.x + q.cosine_sine.x * r.y};
}
Vec2 rotate_out(const Pose& q, Vec2 v) {
  return {q.cosine_sine.x * v.x - q.cosine_sine.y * v.y,
          q.cosine_sine.y * v.x + q.cosine_sine.x * v.y};
}

struct Contact {
  Vec2 dx;     // the particle's correction
  Vec2 point;  // where it acts on the body
};

}  // namespace

void couple_bodies(Particles& p, PositionCorrections& corrections, const NeighbourPassInputs& in,
                   const std::vector<BodyState>& bodies, const BodyGrab& grab, BodyEngine& engine,
                   float dt) {
  if (bodies.empty()) return;
  std::vector<Pose> before(engine.size());
  for (size_t k = 0; k < engine.size(); ++k)
    before[k] = pose_of(engine.body(k));
  if (grab.active && grab.body < engine.size() && bodies[grab.body].def.dynamic) {
    // The sandbox's mouse joint: F = m (k (target - anchor) - c v_anchor).
    b2Body* body = engine.body(grab.body);
    const b2Vec2 anchor = body->GetWorldPoint(b2Vec2(grab.local_anchor.x, grab.local_anchor.y));
    const b2Vec2 v = body->GetLinearVelocityFromWorldPoint(anchor);
    const b2Vec2 stretch(grab.target.x - anchor.x, grab.target.y - anchor.y);
    const float m = body->GetMass();
    body->ApplyForce(b2Vec2(m * (grab.stiffness * stretch.x - grab.damping * v.x),
                            m * (grab.stiffness * stretch.y - grab.damping * v.y)),
                     anchor, true);
  }
  engine.step(dt);

  const std::vector<MaterialConstants>& mc = in.derived.mc;
  float stick_reach = 0;
  for (const MaterialConstants& m : mc)
    stick_reach = std::max(stick_reach, m.stick_distance);
  std::vector<float> material_mu(mc.size());
  for (size_t m = 0; m < mc.size(); ++m)
    material_mu[m] = friction_per_substep(mc[m].friction, dt);
  const NeighbourGrid& grid = in.grid;
  std::vector<uint32_t> candidates;
  std::vector<Contact> contacts;

  for (size_t k = 0; k < engine.size(); ++k) {
    b2Body* body = engine.body(k);
    const BodyDef& def = bodies[k].def;
    const BodyShape& shape = in.derived.body_shapes[k];
    const Pose now = pose_of(body);
    const Pose& then = before[k];
    const float body_mu =
        def.particle_friction ? friction_per_substep(*def.particle_friction, dt) : -1;
    const float body_stick = def.stickiness ? *def.stickiness : -1;

    // Candidates: the grid cells under the body's bounds, grown by how far
    // particles can have moved since they were binned (under h).
    const float reach = shape.reach() + stick_reach + in.settings.h;
    const uint32_t lo = grid.cell_of(now.position.x - reach, now.position.y - reach);
    const uint32_t hi = grid.cell_of(now.position.x + reach, now.position.y + reach);
    const int nx = grid.nx();
    candidates.clear();
    for (int row = static_cast<int>(lo) / nx; row <= static_cast<int>(hi) / nx; ++row)
      for (uint32_t i = grid.cell_begin(row * nx + lo % nx); i < grid.cell_end(row * nx + hi % nx);
           ++i)
        candidates.push_back(i);
    contacts.assign(candidates.size(), {});

    const b2Vec2 center = body->GetWorldCenter();
    const b2Vec2 v_center = body->GetLinearVelocity();
    const float omega = body->GetAngularVelocity();
    in.pool.parallel_for(0, candidates.size(), 512, [&](size_t begin, size_t end) {
      for (size_t c = begin; c < end; ++c) {
        const uint32_t i = candidates[c];
        const MaterialConstants& m = mc[p.material[i]];
        const Vec2 prev{p.px[i], p.py[i]};
        const Vec2 x0{p.x[i], p.y[i]};
        Vec2 local = to_local(now, x0);
        const Vec2 local_prev = to_local(then, prev);
        Vec2 n_local;
        float t;
        bool contact = false;
        if (shape.ray_entry(local_prev, local, &t, &n_local)) {
          // It crossed the surface: back onto the tangent plane at the entry point.
          const Vec2 entry = local_prev + (local - local_prev) * t;
          local += n_local * std::max(0.0f, dot(entry - local, n_local));
          contact = true;
        }
        Vec2 n_inside;
        float d = shape.distance(local, &n_inside);
        if (d < 0 && !contact) {
          n_local = n_inside;
          contact = true;
        }
        Vec2 x = now.position + rotate_out(now, local);
        if (contact) {
          const Vec2 n = rotate_out(now, n_local);
          // Eq. 9-11 with the body's velocity at the point.
          const Vec2 r{x.x - center.x, x.y - center.y};
          const Vec2 v_body{v_center.x - omega * r.y, v_center.y + omega * r.x};
          const Vec2 v_rel = (x - prev) * (1.0f / dt) - v_body;
          const float vn = dot(v_rel, n);
          if (vn < 0) {
            const float mu = body_mu >= 0 ? body_mu : material_mu[p.material[i]];
            const Vec2 v_normal = n * vn;
            x -= (v_normal + (v_rel - v_normal) * mu) * dt;
          }
          // Extraction (Alg. 6 line 15).
          d = shape.distance(to_local(now, x), &n_inside);
          if (d < 0) x += rotate_out(now, n_inside) * (-d);
        } else {
          // Stickiness (6.2): I = -dt k_stick d (1 - d/d_stick) n, applied as dt I.
          const float k_stick = body_stick >= 0 ? body_stick : m.stickiness;
          if (k_stick > 0 && d < m.stick_distance)
            x += rotate_out(now, n_inside) *
                 (-dt * dt * k_stick * d * (1.0f - d / m.stick_distance));
        }
        contacts[c] = {x - x0, x};
      }
    });

    // Apply in candidate order: deterministic sums.
    b2Vec2 impulse(0, 0);
    float angular = 0;
    const float inv_dt = 1.0f / dt;
    for (size_t c = 0; c < candidates.size(); ++c) {
      const Contact& ct = contacts[c];
      if (ct.dx.x == 0 && ct.dx.y == 0) continue;
      const uint32_t i = candidates[c];
      p.x[i] += ct.dx.x;
      p.y[i] += ct.dx.y;
      corrections.corr_x[i] += ct.dx.x;
      corrections.corr_y[i] += ct.dx.y;
      const float mass = mc[p.material[i]].mass;
      const b2Vec2 j(-mass * ct.dx.x * inv_dt, -mass * ct.dx.y * inv_dt);
      impulse += j;
      angular += (ct.point.x - center.x) * j.y - (ct.point.y - center.y) * j.x;
    }
    if (def.dynamic) {
      body->ApplyLinearImpulseToCenter(impulse, true);
      body->ApplyAngularImpulse(angular, true);
    }
  }
}

}  // namespace ooze::detail
