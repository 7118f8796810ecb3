// The walls' mirror images (wall_boundary.cpp, docs/MODEL.md section 7) in the
// relaxation's passes, eight candidates at a time: their kernel sums added to a
// particle's density and near-density, and their push. Each image's term is
// computed by the same operations as in the scalar loops of wall_boundary.cpp,
// which the scalar reference uses; only the order of the sum differs, and it
// is fixed, so the result does not depend on the thread count. x, y and the
// pressures are padded past the last particle (pair_sweep.hpp, padded_copies):
// a block may read beyond its range, and the lanes past it are masked.
#include "pair_kernels.hpp"
#include "simd.hpp"
#include "wall_mirrors.hpp"

namespace ooze::detail {
namespace OOZE_ISA {

namespace {

using simd::vfloat;
using simd::vint;

// Calls fn(j, on, dx, dy, r2) for each block of eight candidates from j and
// each reflection with an image in it, on marking the lanes whose image of
// the candidate is within h of particle i, (dx, dy) from i to the image.
template <class Fn>
void for_each_image_block(const NeighbourPassInputs& in, size_t i, const float* x, const float* y,
                          Fn&& fn) {
  const WallMirrors m(in.settings, x[i], y[i]);
  if (m.count == 0) return;
  const vfloat h2 = simd::splat(in.settings.h * in.settings.h), zero = simd::splat(0.0f);
  const vfloat xi = simd::splat(x[i]), yi = simd::splat(y[i]);
  for_each_candidate_range(in.grid, i, [&](uint32_t b, uint32_t e) {
    const vint end = simd::splat_int(static_cast<int32_t>(e));
    for (uint32_t j = b; j < e; j += simd::kLanes) {
      const vint valid = simd::lane_index(static_cast<int32_t>(j)) < end;
      const vfloat xj = simd::load(x + j), yj = simd::load(y + j);
      for (int k = 0; k < m.count; ++k) {
        const vfloat dx = simd::splat(m.sx[k]) * xj + simd::splat(m.ox[k]) - xi;
        const vfloat dy = simd::splat(m.sy[k]) * yj + simd::splat(m.oy[k]) - yi;
        const vfloat r2 = dx * dx + dy * dy;
        const vint on = valid & (r2 < h2) & (r2 > zero);
        if (simd::any(on)) fn(j, on, dx, dy, r2);
      }
    }
  });
}

}  // namespace

void add_wall_images_eight_lanes(const NeighbourPassInputs& in, size_t i, const float* x,
                                 const float* y, float* rho, float* rho_near) {
  const vfloat one = simd::splat(1.0f), zero = simd::splat(0.0f);
  const vfloat inv_h = simd::splat(1.0f / in.settings.h);
  vfloat density = zero, near_density = zero;
  for_each_image_block(in, i, x, y, [&](uint32_t, vint on, vfloat, vfloat, vfloat r2) {
    const vfloat a = simd::select(on, one - simd::sqrt(r2) * inv_h, zero);  // 1 - q
    density += a * a;                                                       // Alg. 2 line 8
    near_density += a * a * a;                                              // line 9
  });
  *rho += simd::sum(density);
  *rho_near += simd::sum(near_density);
}

Vec2 wall_image_push_eight_lanes(const NeighbourPassInputs& in, size_t i, const float* x,
                                 const float* y, const PassPressureArrays& pressures, float dt2,
                                 bool one_material) {
  const bool forces = pressures.force != nullptr;
  const float* p = forces ? pressures.force : pressures.pressure;
  const float* p_near = forces ? pressures.force_near : pressures.pressure_near;
  const std::vector<MaterialConstants>& mc = in.derived.mc;
  const uint16_t* mat = in.p.material.data();
  const float* attraction = in.derived.pair_attraction.data();
  const size_t nm = in.nmat(), mi = mat[i];
  const vfloat own_attraction = simd::splat(attraction[mi * nm + mi]);
  const vint own_lane = simd::splat_int(static_cast<int32_t>(i));
  const vfloat one = simd::splat(1.0f), zero = simd::splat(0.0f);
  const vfloat inv_h = simd::splat(1.0f / in.settings.h);
  const vfloat p_i = simd::splat(p[i]), p_near_i = simd::splat(p_near[i]);
  const vfloat scale = simd::splat(forces ? 0.5f * dt2 : dt2);
  const vfloat mass_i = simd::splat(mc[mat[i]].mass);
  vfloat push_x = zero, push_y = zero;
  for_each_image_block(in, i, x, y, [&](uint32_t j, vint on, vfloat dx, vfloat dy, vfloat r2) {
    const vfloat r = simd::sqrt(r2), a = one - r * inv_h;
    // Alg. 2 line 18 for the pairs (i, j'), with j's pressures; where materials
    // mix, the pair's impulse over i's mass (density_relaxation.cpp)
    vfloat d =
        scale * ((p_i + simd::load(p + j)) * a + (p_near_i + simd::load(p_near + j)) * a * a);
    if (forces) d = d / mass_i;
    // A net attraction scaled by the pair's attraction factor, as between
    // particles: a neighbour's image pulls as well as pushes, so that at rest
    // it cancels the real neighbours' pull on average. The particle's own
    // image only pushes: its pull would hold a lone drop to a wall, which
    // Clavet's walls do only through stickiness (MODEL.md section 7).
    vfloat attract = own_attraction;
    if (!one_material)
      for (int k = 0; k < simd::kLanes; ++k)
        if (on[k]) attract[k] = attraction[mi * nm + mat[j + k]];
    const vint own = simd::lane_index(static_cast<int32_t>(j)) == own_lane;
    d = simd::select(d < zero, simd::select(own, zero, d * attract), d);
    if (pressures.rest) {
      // The cohesion's fixed repulsion between unlike materials, as between
      // particles (density_relaxation.cpp); a particle's own image is alike.
      const RestPairPressures& rest = *pressures.rest;
      for (int k = 0; k < simd::kLanes; ++k) {
        if (!on[k]) continue;
        const size_t mj = mat[j + k];
        const float w = in.derived.pair_cohesion_shortfall[mi * nm + mj];
        if (w == 0.0f) continue;
        const float rest_d =
            scale[k] * rest.pair_term(i, j + k, a[k]) / (forces ? mass_i[k] : 1.0f);
        d[k] += cohesion_repulsion(w, rest_d);
      }
    }
    vfloat share = d;
    if (!forces && one_material) {
      share = d * simd::splat(0.5f);  // half each, the paper's D / 2 for one material
    } else if (!forces) {             // lines 19-20: the split in inverse proportion to mass
      vfloat mass_j = one;
      for (int k = 0; k < simd::kLanes; ++k)
        if (on[k]) mass_j[k] = mc[mat[j + k]].mass;
      share = d * mass_j / (mass_i + mass_j);
    }
    push_x -= simd::select(on, share * dx / r, zero);
    push_y -= simd::select(on, share * dy / r, zero);
  });
  return {simd::sum(push_x), simd::sum(push_y)};
}

}  // namespace OOZE_ISA
}  // namespace ooze::detail
