// Springs: adjustment (Clavet et al. 2005 Algorithm 4, with section 5.1's
// elastic springs) and displacements (Algorithm 3).
//
// Springs join particles of the same spring material and are stored at both
// ends (particles.hpp). Both ends compute the same length r from the same two
// positions and apply the same update to the same rest length, so the two
// copies stay bit-identical without any communication between threads.
#include <algorithm>
#include <cmath>

#include "world_state.hpp"

namespace ooze::detail {

namespace {
constexpr size_t kBlock = 2048;

struct BlockOutput {
  std::vector<uint32_t> count;  // springs per particle of the block
  std::vector<uint32_t> partner;
  std::vector<float> rest;
};
}  // namespace

void adjust_springs(WorldState& s, float dt) {
  const size_t n = s.n();
  const float h = s.settings.h, h2 = h * h;
  const Particles& p = s.p;
  const Springs& old = s.springs;
  const size_t blocks = ThreadPool::chunk_count(0, n, kBlock);
  std::vector<BlockOutput> out(blocks);

  s.threads_pool().parallel_for(0, n, kBlock, [&](size_t begin, size_t end) {
    BlockOutput& o = out[begin / kBlock];
    o.count.assign(end - begin, 0);
    std::vector<uint32_t> linked;
    for (size_t i = begin; i < end; ++i) {
      const MaterialConstants& m = s.mc[p.material[i]];
      if (m.springs == SpringMode::kNone) continue;
      const size_t first = o.partner.size();
      // The current indices of i's partners, sorted: the search for new
      // springs below walks them alongside the neighbours (which come in
      // increasing index order) instead of scanning every spring for every
      // neighbour.
      linked.clear();
      // Existing springs: plastic flow of the rest length, then removal.
      for (uint32_t k = old.offset[i]; k < old.offset[i + 1]; ++k) {
        const uint32_t j = s.index_of_id[old.partner[k]];
        if (j == kNoIndex) continue;  // the partner was removed
        linked.push_back(j);
        const float dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
        const float r = std::sqrt(dx * dx + dy * dy);
        float rest = old.rest[k];
        if (m.springs == SpringMode::kPlastic) {
          // Alg. 4 lines 6-11: dL = dt alpha sign(r - L) max(0, |r - L| - gamma L)
          if (r > rest + m.yield_stretch * rest)
            rest += dt * m.alpha_stretch * (r - rest - m.yield_stretch * rest);
          else if (r < rest - m.yield_compress * rest)
            rest -= dt * m.alpha_compress * (rest - m.yield_compress * rest - r);
          if (rest > h) continue;  // Alg. 4 lines 13-14
        } else if (m.tear_ratio > 0 && r > m.tear_ratio * rest) {
          continue;  // an elastic spring torn apart
        }
        o.partner.push_back(old.partner[k]);
        o.rest.push_back(rest);
      }
      // New springs with rest length r_ij (Alg. 4 line 5): plastic materials with
      // every neighbour, elastic ones only when one of the pair is newborn (5.1).
      std::sort(linked.begin(), linked.end());
      size_t next_linked = 0;
      for_each_neighbour(s, p.x.data(), p.y.data(), i, h2,
                         [&](uint32_t j, float dx, float dy, float) {
                           while (next_linked < linked.size() && linked[next_linked] < j)
                             ++next_linked;
                           if (next_linked < linked.size() && linked[next_linked] == j) return;
                           if (p.material[j] != p.material[i]) return;
                           if (m.springs == SpringMode::kElastic && !p.newborn[i] && !p.newborn[j])
                             return;
                           o.partner.push_back(p.id[j]);
                           o.rest.push_back(std::sqrt(dx * dx + dy * dy));
                         });
      o.count[i - begin] = static_cast<uint32_t>(o.partner.size() - first);
    }
  });

  // Concatenate the blocks in order.
  Springs& next = s.springs_scratch;
  next.offset.resize(n + 1);
  next.offset[0] = 0;
  size_t total = 0;
  for (size_t b = 0; b < blocks; ++b)
    total += out[b].partner.size();
  next.partner.resize(total);
  next.rest.resize(total);
  size_t at = 0;
  for (size_t b = 0; b < blocks; ++b) {
    const size_t begin = b * kBlock;
    for (size_t k = 0; k < out[b].count.size(); ++k)
      next.offset[begin + k + 1] = next.offset[begin + k] + out[b].count[k];
    std::copy(out[b].partner.begin(), out[b].partner.end(), next.partner.begin() + at);
    std::copy(out[b].rest.begin(), out[b].rest.end(), next.rest.begin() + at);
    at += out[b].partner.size();
  }
  std::swap(s.springs, next);
  std::fill(s.p.newborn.begin(), s.p.newborn.end(), 0);
}

void apply_spring_displacements(WorldState& s, float dt) {
  const size_t n = s.n();
  const float h = s.settings.h;
  const float dt2 = dt * dt;
  const Particles& p = s.p;
  const Springs& sp = s.springs;
  s.disp_x.resize(n);
  s.disp_y.resize(n);
  s.threads_pool().parallel_for(0, n, kBlock, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      float dx_sum = 0, dy_sum = 0;
      const float k_spring = s.mc[p.material[i]].k_spring;
      for (uint32_t k = sp.offset[i]; k < sp.offset[i + 1]; ++k) {
        const uint32_t j = s.index_of_id[sp.partner[k]];
        const float dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
        const float r = std::sqrt(dx * dx + dy * dy);
        float ux, uy;
        if (r > 1e-6f * h) {
          ux = dx / r;
          uy = dy / r;
        } else {
          const Vec2 d = coincident_direction(p.id[i], p.id[j]);
          ux = d.x;
          uy = d.y;
        }
        const float rest = sp.rest[k];
        // Alg. 3 line 2: D = dt^2 k_spring (1 - L/h)(L - r) r_ij; x_i -= D/2 (line 3)
        const float d = dt2 * k_spring * (1.0f - rest / h) * (rest - r);
        dx_sum -= 0.5f * d * ux;
        dy_sum -= 0.5f * d * uy;
      }
      s.disp_x[i] = dx_sum;
      s.disp_y[i] = dy_sum;
    }
  });
  apply_displacements(s);
}

}  // namespace ooze::detail
