// Sources emit particles; drains, lifetimes and the particle cap take them away
// or hold them back. Runs at the start of every substep (Alg. 1, extended).
#include <algorithm>
#include <cmath>
#include <limits>

#include "world_state.hpp"

namespace ooze::detail {

namespace {

bool inside_drain(const Drain& d, float x, float y) {
  if (d.shape == Drain::Shape::kCircle) {
    const float dx = x - d.center.x, dy = y - d.center.y;
    return dx * dx + dy * dy <= d.radius * d.radius;
  }
  return std::fabs(x - d.center.x) <= d.half_extents.x &&
         std::fabs(y - d.center.y) <= d.half_extents.y;
}

void emit(const WorldDefinition& definition, DynamicState& state,
          std::vector<std::string>& messages, float dt) {
  const double t = state.time;
  const float spacing = definition.settings.spacing;
  for (size_t k = 0; k < definition.sources.size(); ++k) {
    const Source& src = definition.sources[k];
    SourceState& st = state.source_state[k];
    if (t < src.start_time || (src.stop_time > 0 && t >= src.stop_time)) continue;
    if (src.limit > 0 && st.emitted >= src.limit) continue;
    st.accumulator += static_cast<double>(src.rate) * dt;
    int64_t count = static_cast<int64_t>(std::floor(st.accumulator));
    st.accumulator -= static_cast<double>(count);
    if (src.limit > 0) count = std::min(count, src.limit - st.emitted);
    const int64_t room = definition.settings.particle_cap - static_cast<int64_t>(state.p.size());
    if (count > room) {
      count = std::max<int64_t>(room, 0);
      if (!state.cap_reported) {
        state.cap_reported = true;
        messages.push_back("particle cap of " + std::to_string(definition.settings.particle_cap) +
                           " reached: sources stop emitting");
      }
    }
    const Vec2 dir = normalized(src.direction);
    const Vec2 across{-dir.y, dir.x};
    const int lanes = std::max(1, static_cast<int>(std::lround(src.width / spacing)));
    for (int64_t e = 0; e < count; ++e) {
      // Lanes across the nozzle in turn, spread along the jet by the time within
      // the substep at which each particle is due, plus a small jitter.
      const int lane = static_cast<int>(st.emitted % lanes);
      const float lateral = (lanes == 1 ? 0.0f : ((lane + 0.5f) / lanes - 0.5f) * src.width) +
                            (random_unit(state.rng) - 0.5f) * 0.1f * spacing;
      const float along =
          src.speed * dt * (static_cast<float>(e) + 0.5f) / static_cast<float>(count);
      const float angle = (random_unit(state.rng) - 0.5f) * src.spread;
      const Vec2 v = rotate(dir, angle) * src.speed;
      const Vec2 pos = src.position + across * lateral + dir * along;
      const float life = src.lifetime > 0 ? src.lifetime : std::numeric_limits<float>::infinity();
      state.p.push_back(pos.x, pos.y, v.x, v.y, static_cast<uint16_t>(src.material),
                        state.next_id++, life);
      ++st.emitted;
    }
  }
}

}  // namespace

void emit_and_remove(const WorldDefinition& definition, bool any_springs, DynamicState& state,
                     std::vector<std::string>& messages, float dt) {
  emit(definition, state, messages, dt);
  const size_t n = state.p.size();
  extend_spring_rows(state, any_springs);  // new particles start with no springs
  if (definition.drains.empty()) {
    // Only lifetimes can remove particles.
    bool any_mortal = false;
    for (const Source& src : definition.sources)
      any_mortal = any_mortal || src.lifetime > 0;
    if (!any_mortal) return;
  }
  std::vector<uint8_t> keep(n, 1);
  size_t removed = 0;
  for (size_t i = 0; i < n; ++i) {
    state.p.life[i] -= dt;
    bool gone = state.p.life[i] <= 0;
    for (const Drain& d : definition.drains)
      gone = gone || inside_drain(d, state.p.x[i], state.p.y[i]);
    if (gone) {
      keep[i] = 0;
      ++removed;
    }
  }
  if (removed == 0) return;
  remove_particles(state, keep);
}

}  // namespace ooze::detail
