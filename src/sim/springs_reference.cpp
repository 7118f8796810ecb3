// The plain scalar implementation of the spring pass (Clavet et al. 2005
// Algorithm 4 with section 5.1's elastic springs, then Algorithm 3), kept as
// the reference that the vectorised pass in springs.cpp is tested against
// (tests/reference_passes_test.cpp). Not used by the solver.
//
// For each particle with a spring material, in index order: each spring of
// its row (partners with higher ids) whose partner is still present has its
// rest length L adjusted (plastic) or is torn (elastic, beyond tear_ratio L),
// and if kept moves both ends by D/2, D = dt^2 k_spring (1 - L/h)(L - r).
// Then the particle makes new springs with rest length r to the neighbours
// within h of its material with a higher id that its row did not hold at the
// start of the substep: every such neighbour for a plastic material, a
// newborn pair only for an elastic one. All rows are rebuilt and replaced at
// the end.
#include <algorithm>
#include <cmath>

#include "world_state.hpp"

namespace ooze::detail {

namespace {

// Alg. 4 lines 6-14 for one spring: the adjusted rest length, or false when
// the spring goes.
bool adjust_rest_length(const MaterialConstants& m, float dt, float h, float r, float* rest) {
  const float L = *rest;
  if (m.springs == SpringMode::kPlastic) {
    if (r > L + m.yield_stretch * L)
      *rest = L + dt * m.alpha_stretch * (r - L - m.yield_stretch * L);
    else if (r < L - m.yield_compress * L)
      *rest = L - dt * m.alpha_compress * (L - m.yield_compress * L - r);
    return *rest <= h;
  }
  return !(m.tear_ratio > 0 && r > m.tear_ratio * L);
}

}  // namespace

void relax_springs_reference(const NeighbourPassInputs& in,
                             const std::vector<uint32_t>& index_of_id, Springs& springs,
                             PositionCorrections& out, float dt) {
  const size_t n = in.n();
  const float h = in.settings.h, h2 = h * h, dt2 = dt * dt, coincident = kCoincidentFraction * h;
  const Particles& p = in.p;
  const size_t ids = springs.ids();
  std::vector<std::vector<uint32_t>> partners(ids);
  std::vector<std::vector<float>> rests(ids);
  out.disp_x.assign(n, 0.0f);
  out.disp_y.assign(n, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t a = p.id[i];
    const MaterialConstants& m = in.derived.mc[p.material[i]];
    if (m.springs == SpringMode::kNone) continue;
    const Springs::Row row = springs.row(a);
    std::vector<uint32_t> linked;  // the partners present at the start
    for (uint32_t k = 0; k < row.count; ++k) {
      const uint32_t j = index_of_id[row.partner[k]];
      if (j == kNoIndex) continue;  // the partner was removed
      linked.push_back(row.partner[k]);
      const float dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
      const float r = std::sqrt(dx * dx + dy * dy);
      float rest = row.rest[k];
      if (!adjust_rest_length(m, dt, h, r, &rest)) continue;
      Vec2 u{dx / std::max(r, coincident), dy / std::max(r, coincident)};
      if (r <= coincident) u = coincident_direction(a, row.partner[k]);
      const float d = dt2 * m.k_spring * (1.0f - rest / h) * (rest - r);  // Alg. 3 line 2
      out.disp_x[i] -= 0.5f * d * u.x;                                    // line 3
      out.disp_y[i] -= 0.5f * d * u.y;
      out.disp_x[j] += 0.5f * d * u.x;
      out.disp_y[j] += 0.5f * d * u.y;
      partners[a].push_back(row.partner[k]);
      rests[a].push_back(rest);
    }
    const bool newborn_only = m.springs != SpringMode::kPlastic && !p.newborn[i];
    for_each_candidate_range(in.grid, i, [&](uint32_t b, uint32_t e) {
      for (uint32_t j = b; j < e; ++j) {
        const float dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], r2 = dx * dx + dy * dy;
        if (j == i || r2 >= h2 || p.id[j] <= a || p.material[j] != p.material[i]) continue;
        if (newborn_only && !p.newborn[j]) continue;
        if (std::find(linked.begin(), linked.end(), p.id[j]) != linked.end()) continue;
        partners[a].push_back(p.id[j]);  // Alg. 4 line 5: L = r
        rests[a].push_back(std::sqrt(r2));
      }
    });
  }
  Springs::Flat flat;
  for (size_t a = 0; a < ids; ++a) {
    flat.count.push_back(static_cast<uint32_t>(partners[a].size()));
    flat.partner.insert(flat.partner.end(), partners[a].begin(), partners[a].end());
    flat.rest.insert(flat.rest.end(), rests[a].begin(), rests[a].end());
  }
  springs.assign(flat);
}

}  // namespace ooze::detail
