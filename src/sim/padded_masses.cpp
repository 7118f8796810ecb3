// The particles' masses as the pair kernels read them: per material, and per
// particle padded for eight-wide loads.
#include <algorithm>

#include "simd.hpp"
#include "world_state.hpp"

namespace ooze::detail {

bool fill_padded_masses(const Particles& p, const std::vector<MaterialConstants>& mc,
                        ThreadPool& pool, PaddedParticles& padded) {
  const size_t n = p.size();
  const uint16_t* mat = p.material.data();
  // In parallel: two passes a substep call this, and on two threads a serial
  // scan of the materials was a measurable share of the substep.
  constexpr size_t kScanGrain = 32768;
  std::vector<uint8_t> chunk_mixed(ThreadPool::chunk_count(0, n, kScanGrain), 0);
  pool.parallel_for(0, n, kScanGrain, [&](size_t begin, size_t end) {
    bool mixed = false;
    for (size_t i = begin; i < end; ++i)  // no early exit: the compiler vectorises this
      mixed |= mat[i] != mat[0];
    chunk_mixed[begin / kScanGrain] = mixed;
  });
  if (std::find(chunk_mixed.begin(), chunk_mixed.end(), 1) == chunk_mixed.end())
    return true;  // the passes' one-material path needs no masses
  padded.mass.resize(n + simd::kLanes);
  pool.parallel_for(0, n, kScanGrain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i)
      padded.mass[i] = mc[mat[i]].mass;
  });
  std::fill(padded.mass.begin() + n, padded.mass.end(), 1.0f);
  return false;
}

std::vector<float> material_masses(const std::vector<MaterialConstants>& mc) {
  std::vector<float> mass(mc.size());
  for (size_t m = 0; m < mass.size(); ++m)
    mass[m] = mc[m].mass;
  return mass;
}

}  // namespace ooze::detail
