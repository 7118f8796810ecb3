// Stages that touch one particle at a time: body forces (Alg. 1 line 3),
// prediction (Alg. 1 lines 8-10) and the velocity update (Alg. 1 line 20).
#include <cmath>

#include "world_state.hpp"

namespace ooze::detail {

namespace {
constexpr size_t kGrain = 4096;
}

void apply_forces(Particles& p, Vec2 gravity, const UserForce& force, ThreadPool& pool, float dt) {
  float* vx = p.vx.data();
  float* vy = p.vy.data();
  const float* x = p.x.data();
  const float* y = p.y.data();
  pool.parallel_for(0, p.size(), kGrain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      // v_i += dt g
      vx[i] += dt * gravity.x;
      vy[i] += dt * gravity.y;
    }
    if (!force.active || force.radius <= 0) return;
    // A radial push or pull, falling linearly to zero at the radius.
    for (size_t i = begin; i < end; ++i) {
      const float dx = x[i] - force.center.x, dy = y[i] - force.center.y;
      const float r = std::sqrt(dx * dx + dy * dy);
      if (r >= force.radius || r <= 0) continue;
      const float a = dt * force.strength * (1.0f - r / force.radius) / r;
      vx[i] += a * dx;
      vy[i] += a * dy;
    }
  });
}

void predict_positions(Particles& p, PositionCorrections& corrections, ThreadPool& pool, float dt) {
  corrections.corr_x.resize(p.size());
  corrections.corr_y.resize(p.size());
  pool.parallel_for(0, p.size(), kGrain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      corrections.corr_x[i] = 0.0f;  // cleared here, in parallel, rather than by a serial assign
      corrections.corr_y[i] = 0.0f;
      // x_prev = x; x += dt v
      p.px[i] = p.x[i];
      p.py[i] = p.y[i];
      p.x[i] += dt * p.vx[i];
      p.y[i] += dt * p.vy[i];
    }
  });
}

void apply_displacements(Particles& p, PositionCorrections& corrections, ThreadPool& pool) {
  PositionCorrections& c = corrections;
  pool.parallel_for(0, p.size(), kGrain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      p.x[i] += c.disp_x[i];
      p.y[i] += c.disp_y[i];
      c.corr_x[i] += c.disp_x[i];
      c.corr_y[i] += c.disp_y[i];
    }
  });
}

void apply_velocity_changes(Particles& p, const VelocityChanges& dv, ThreadPool& pool) {
  pool.parallel_for(0, p.size(), kGrain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      p.vx[i] += dv.dvx[i];
      p.vy[i] += dv.dvy[i];
    }
  });
}

void clear_newborn(Particles& p, ThreadPool& pool) {
  pool.parallel_for(0, p.size(), 65536, [&](size_t begin, size_t end) {
    std::fill(p.newborn.begin() + begin, p.newborn.begin() + end, 0);
  });
}

namespace {

// The ids of the first eight bad particles, and why they are bad.
void describe_failure(const Particles& p, float blowup_speed, Failure* failure) {
  const float limit2 = blowup_speed * blowup_speed;
  failure->particle_ids.clear();
  bool any_nan = false;
  for (size_t i = 0; i < p.size() && failure->particle_ids.size() < 8; ++i) {
    const float v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
    const bool nan = !std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.vx[i]) ||
                     !std::isfinite(p.vy[i]);
    if (nan || !(v2 <= limit2)) {
      failure->particle_ids.push_back(p.id[i]);
      any_nan = any_nan || nan;
    }
  }
  failure->reason = any_nan ? "NaN or infinite particle state"
                            : "blow-up: particle speed above blowup_speed " +
                                  std::to_string(blowup_speed) + " m/s";
}

}  // namespace

bool update_velocities(Particles& p, const PositionCorrections& corrections, float blowup_speed,
                       ThreadPool& pool, Failure* failure, float dt) {
  const float inv_dt = 1.0f / dt;
  const float limit2 = blowup_speed * blowup_speed;
  const float* corr_x = corrections.corr_x.data();
  const float* corr_y = corrections.corr_y.data();
  // Each chunk records its first bad particle; chunks are combined in order.
  const size_t chunks = ThreadPool::chunk_count(0, p.size(), kGrain);
  std::vector<uint32_t> first_bad(chunks, kNoIndex);
  pool.parallel_for(0, p.size(), kGrain, [&](size_t begin, size_t end) {
    uint32_t bad = kNoIndex;
    for (size_t i = begin; i < end; ++i) {
      // v = (x - x_prev) / dt, computed as v + corrections / dt (apply_displacements)
      // The predicted speed is checked too: a wall can take back a velocity
      // of 1e26 m/s (an absurd gravity) and leave a small one by cancellation.
      // Such a particle keeps its predicted velocity, so the report names it.
      // !(v2 <= limit2) also catches NaN.
      const float predicted2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
      if (!(predicted2 <= limit2)) {
        if (bad == kNoIndex) bad = static_cast<uint32_t>(i);
        continue;
      }
      const float vx = p.vx[i] + corr_x[i] * inv_dt;
      const float vy = p.vy[i] + corr_y[i] * inv_dt;
      p.vx[i] = vx;
      p.vy[i] = vy;
      const float v2 = vx * vx + vy * vy;
      if (!(v2 <= limit2) && bad == kNoIndex) bad = static_cast<uint32_t>(i);
    }
    first_bad[begin / kGrain] = bad;
  });
  for (uint32_t bad : first_bad)
    if (bad != kNoIndex) {
      describe_failure(p, blowup_speed, failure);
      return false;
    }
  return true;
}

}  // namespace ooze::detail
