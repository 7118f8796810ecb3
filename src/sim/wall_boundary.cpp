// The domain's walls seen by the relaxation as mirrors (docs/MODEL.md
// section 7): a particle within h of a wall has, beyond it, the mirror images
// of its neighbours (and of itself), as if the fluid went on reflected.
//
// Without them, a particle within h of a wall is missing the neighbours the
// wall cuts off: its density is low, the relaxation pulls it towards the wall,
// and the floor collects a layer packed well above the fluid's density. With
// them, each image j' of a neighbour j (reflected in one wall, or in two near
// a corner) adds its kernel to the density and near-density of i (Alg. 2
// lines 8-9) and moves i as the pair (i, j') would (line 18, with j's
// pressures and mass; where materials mix, as the impulse of their pressure
// masses over i's mass). A neighbour's image pulls with the pair's
// attraction factor as well as pushing: at rest the images balance the real
// neighbours through both, and images that only pushed fed the fluid (a pool
// at 4.4 spacings boiled). The particle's own image only pushes: its pull
// would hold a lone drop to a wall, which Clavet's walls do only through
// stickiness.
// Only where there is fluid is there an image, so a free surface meeting a
// wall stays free. The walls are fixed: the image's share of the push goes
// nowhere. WorldSettings::mirror_walls turns this on.
//
// These scalar loops are the scalar reference's (density_relaxation_reference.cpp);
// the relaxation's passes sum the same terms eight candidates at a time
// (wall_images.cpp).
#include <cmath>

#include "wall_mirrors.hpp"
#include "world_state.hpp"

namespace ooze::detail {

namespace {

// Calls fn(j, dx, dy, r2) for each image j' within h of particle i, dx, dy
// from i to j'.
template <class Fn>
void for_each_image(const NeighbourPassInputs& in, size_t i, const float* x, const float* y,
                    Fn&& fn) {
  const WallMirrors m(in.settings, x[i], y[i]);
  if (m.count == 0) return;
  const float h2 = in.settings.h * in.settings.h;
  for_each_candidate_range(in.grid, i, [&](uint32_t b, uint32_t e) {
    for (uint32_t j = b; j < e; ++j)
      for (int k = 0; k < m.count; ++k) {
        const float dx = m.sx[k] * x[j] + m.ox[k] - x[i], dy = m.sy[k] * y[j] + m.oy[k] - y[i];
        const float r2 = dx * dx + dy * dy;
        if (r2 < h2 && r2 > 0) fn(j, dx, dy, r2);
      }
  });
}

}  // namespace

bool near_a_wall(const WorldSettings& set, float x, float y) {
  return near_either_wall(x, set.width, set.h) || near_either_wall(y, set.height, set.h);
}

void add_wall_images(const NeighbourPassInputs& in, size_t i, const float* x, const float* y,
                     float* rho, float* rho_near) {
  const float inv_h = 1.0f / in.settings.h;
  for_each_image(in, i, x, y, [&](uint32_t, float, float, float r2) {
    const float a = 1.0f - std::sqrt(r2) * inv_h;  // 1 - q
    *rho += a * a;                                 // Alg. 2 line 8
    *rho_near += a * a * a;                        // line 9
  });
}

Vec2 wall_image_push(const NeighbourPassInputs& in, size_t i, const float* x, const float* y,
                     const PassPressureArrays& pressures, float dt2) {
  const float* pressure = pressures.pressure;
  const float* pressure_near = pressures.pressure_near;
  const float* force = pressures.force;
  const float* force_near = pressures.force_near;
  const float inv_h = 1.0f / in.settings.h;
  const std::vector<MaterialConstants>& mc = in.derived.mc;
  const size_t mi = in.p.material[i];
  const float mass_i = mc[mi].mass;
  Vec2 push{0, 0};
  for_each_image(in, i, x, y, [&](uint32_t j, float dx, float dy, float r2) {
    const size_t mj = in.p.material[j];
    const float r = std::sqrt(r2), a = 1.0f - r * inv_h;
    // Alg. 2 line 18 for the pair (i, j'), with j's pressures; where materials
    // mix, the pair's impulse over i's mass (density_relaxation.cpp)
    float d = force ? 0.5f * dt2 *
                          ((force[i] + force[j]) * a + (force_near[i] + force_near[j]) * a * a) /
                          mass_i
                    : dt2 * ((pressure[i] + pressure[j]) * a +
                             (pressure_near[i] + pressure_near[j]) * a * a);
    // A net attraction scaled by the pair's attraction factor, as between
    // particles; the particle's own image only pushes (MODEL.md section 7).
    if (d < 0) d = j == i ? 0.0f : d * in.derived.pair_attraction[mi * in.nmat() + mj];
    const float shortfall = in.derived.pair_cohesion_shortfall[mi * in.nmat() + mj];
    if (pressures.rest && shortfall != 0.0f) {
      // The cohesion's fixed repulsion (density_relaxation.cpp)
      const RestPairPressures& rest = *pressures.rest;
      const float rest_d =
          (force ? 0.5f * dt2 : dt2) * rest.pair_term(i, j, a) / (force ? mass_i : 1.0f);
      d += cohesion_repulsion(shortfall, rest_d);
    }
    const float share = force ? d : d * mc[mj].mass / (mass_i + mc[mj].mass);  // lines 19-20
    push.x -= share * dx / r;
    push.y -= share * dy / r;
  });
  return push;
}

}  // namespace ooze::detail
