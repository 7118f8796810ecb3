// Visiting every pair of neighbours once (Newton's third law), eight
// candidates at a time, with results that do not depend on the thread count.
//
// The pair passes of Clavet et al. 2005 (Alg. 2 density and displacement,
// Alg. 5 viscosity) are sums of pair terms whose two halves are equal, or
// equal and opposite. A gather loop computes every pair twice, once from each
// end; here each pair is computed by its lower-index particle only, which
// adds its half to its own sum and scatters the other half into the partner's
// accumulator. That halves the candidates: of the three rows of cells around
// a particle (neighbour_grid.hpp), it scans the part of its own row after it
// and the row above.
//
// Determinism. A particle's partners lie in its own row (lower index) or in
// the row below. Its terms are kept in two accumulators with one writer each:
//   row[k][j]   its own lane sums plus the terms from lower-index particles
//               of its row, written by the thread processing its row;
//   below[k][j] the terms from the row below, written by the thread
//               processing that row.
// Rows are whole within a chunk of work and each is processed in index order,
// so every accumulator receives its terms in the same order whatever the
// thread count or chunking; the caller adds row + below after the sweep.
// The eight-lane read-modify-writes never cross into another row's
// accumulators (the ForwardRanges limits): a block that would is written lane
// by lane.
#pragma once

#include <algorithm>
#include <initializer_list>
#include <type_traits>
#include <vector>

#include "ooze/thread_pool.hpp"
#include "simd.hpp"
#include "world_state.hpp"

namespace ooze::detail {

// Calls f(std::true_type{}) or f(std::false_type{}): a run-time flag made a
// compile-time one, so that the pair loops carry no branch on it.
template <class F>
void with_flag(bool flag, F&& f) {
  if (flag)
    f(std::true_type{});
  else
    f(std::false_type{});
}

// The padded copies the eight-lane loads read, made in
// one parallel loop: each copy's kLanes extra entries are set to its pad.
struct PaddedCopy {
  const std::vector<float>* from;
  std::vector<float>* to;
  float pad;
};
inline void padded_copies(ThreadPool& pool, std::initializer_list<PaddedCopy> copies) {
  size_t n = 0;
  for (const PaddedCopy& c : copies) {
    n = c.from->size();
    c.to->resize(n + simd::kLanes);
    std::fill(c.to->begin() + n, c.to->end(), c.pad);
  }
  pool.parallel_for(0, n, 16384, [&](size_t begin, size_t end) {
    for (const PaddedCopy& c : copies)
      std::copy(c.from->begin() + begin, c.from->begin() + end, c.to->begin() + begin);
  });
}

// Chunks of whole rows of cells holding about `particles` each: chunk k is
// rows [cut[k], cut[k + 1]). The pool's even shares of chunks are then even
// shares of particles, the same particles each thread has in the other
// passes (thread_pool.hpp).
inline std::vector<int> row_chunks(const NeighbourGrid& g, uint32_t particles = 2048) {
  std::vector<int> cut{0};
  for (int row = 0; row < g.ny(); ++row)
    if (g.row_begin(row + 1) - g.row_begin(cut.back()) >= particles || row + 1 == g.ny())
      cut.push_back(row + 1);
  return cut;
}

// A pair term t split between the pair's particles in inverse proportion to
// mass (MODEL.md section 4): t m_j / (m_i + m_j) for i and t m_i / (m_i + m_j)
// for j; half each, as in the paper, for one material. pmass is padded.
template <bool kOneMaterial>
inline void mass_shares(simd::vfloat t, simd::vfloat mass_i, const float* pmass, uint32_t j,
                        simd::vfloat* share_i, simd::vfloat* share_j) {
  if constexpr (kOneMaterial) {
    *share_i = *share_j = t * 0.5f;
  } else {
    const simd::vfloat mass_j = simd::load(pmass + j), inv_total = 1.0f / (mass_i + mass_j);
    *share_i = t * mass_j * inv_total;
    *share_j = t * mass_i * inv_total;
  }
}

// A pair's shares along the unit vector u from i to j, in opposite directions:
// -share_i u to i and +share_j u to j.
inline void opposite_terms(simd::vfloat share_i, simd::vfloat share_j, simd::vfloat ux,
                           simd::vfloat uy, simd::vfloat* to_i, simd::vfloat* to_j) {
  to_i[0] = -share_i * ux;
  to_i[1] = -share_i * uy;
  to_j[0] = share_j * ux;
  to_j[1] = share_j * uy;
}

// A pair term t acting along the unit vector u from i to j, equal and opposite
// (Newton's third law), the shares by mass_shares; with one material t is
// already the half each particle gets (the 1/2 folded into the kernel's
// constant).
template <bool kOneMaterial>
inline void opposite_pair_terms(simd::vfloat t, simd::vfloat ux, simd::vfloat uy,
                                simd::vfloat mass_i, const float* pmass, uint32_t j,
                                simd::vfloat* to_i, simd::vfloat* to_j) {
  simd::vfloat share_i = t, share_j = t;
  if constexpr (!kOneMaterial) mass_shares<false>(t, mass_i, pmass, j, &share_i, &share_j);
  opposite_terms(share_i, share_j, ux, uy, to_i, to_j);
}

template <int K>
struct PairSums {
  float* row[K];    // n entries each
  float* below[K];  // n entries each
};

namespace pair_sweep_detail {

// One candidate range of particle i, [begin, end): the kernel's terms for i go
// to own, those for the partners are added to acc (this thread's up to limit,
// see above).
// (Blocks aligned to multiples of eight, so that consecutive particles' blocks
// coincide in the store buffer, measured 10% slower: the extra lanes and mask.)
// Always inlined, with the kernel: a kernel called through a reference keeps
// its captured constants in memory, which the accumulator stores may alias, so
// the compiler reloads them every iteration.
template <int K, class Pair>
__attribute__((always_inline)) inline void scan_range(Pair& pair, uint32_t begin, uint32_t end,
                                                      uint32_t limit, float* const* acc,
                                                      simd::vfloat* own) {
  const simd::vint last = simd::splat_int(static_cast<int32_t>(end));
  for (uint32_t j = begin; j < end; j += simd::kLanes) {
    const simd::vint valid = simd::lane_index(static_cast<int32_t>(j)) < last;
    simd::vfloat to_i[K], to_j[K];
    pair(j, valid, to_i, to_j);
    for (int k = 0; k < K; ++k)
      own[k] += to_i[k];
    if (j + simd::kLanes <= limit) {
      for (int k = 0; k < K; ++k)
        simd::store(acc[k] + j, simd::load(acc[k] + j) + to_j[k]);
    } else {
      for (uint32_t l = 0; l < end - j && l < simd::kLanes; ++l)
        for (int k = 0; k < K; ++k)
          acc[k][j + l] += to_j[k][l];
    }
  }
}

}  // namespace pair_sweep_detail

// For every particle i, in parallel over rows of cells: pair = make_pair(i),
// then pair(j, valid, to_i, to_j) for each block of eight candidates j..j+7
// after i in its row and in the row above. valid marks the candidate lanes;
// the kernel tests the distance itself and must leave zero in every lane of
// to_i and to_j that is not a pair within h. Afterwards the sum of particle i's
// terms is row[k][i] + below[k][i]. Positions are read through the kernel; the
// arrays it loads eight at a time need simd::kLanes of padding.
template <int K, class MakePair>
void sweep_pairs_once(const NeighbourGrid& g, ThreadPool& pool, const PairSums<K>& sums,
                      MakePair&& make_pair) {
  if (g.row_begin(g.ny()) == 0) return;  // no particles
  const int nx = g.nx();
  const std::vector<int> cut = row_chunks(g);
  pool.parallel_for(
      0, cut.size() - 1, 1, [&](size_t first_chunk, size_t end_chunk) __attribute__((flatten)) {
        const int first_row = cut[first_chunk], end_row = cut[end_chunk];
        for (int cy = first_row; cy < end_row; ++cy) {
          const uint32_t row_b = g.row_begin(cy), row_e = g.row_begin(cy + 1);
          if (row_b == row_e) continue;
          // This thread is the only writer of this row's row sums and of the row
          // above's below sums; the row below's thread cleared this row's.
          const uint32_t above_e = g.row_begin(cy + 2);
          for (int k = 0; k < K; ++k) {
            std::fill(sums.row[k] + row_b, sums.row[k] + row_e, 0.0f);
            std::fill(sums.below[k] + row_e, sums.below[k] + above_e, 0.0f);
            if (cy == 0 || g.row_begin(cy - 1) == row_b)
              std::fill(sums.below[k] + row_b, sums.below[k] + row_e, 0.0f);
          }
          for (int cx = 0; cx < nx; ++cx) {
            const uint32_t cell = static_cast<uint32_t>(cy * nx + cx);
            const uint32_t cell_b = g.cell_begin(cell), cell_e = g.cell_end(cell);
            if (cell_b == cell_e) continue;
            const NeighbourGrid::ForwardRanges r = g.forward_ranges(cx, cy);
            for (uint32_t i = cell_b; i < cell_e; ++i) {
              auto pair = make_pair(i);
              simd::vfloat own[K];
              for (int k = 0; k < K; ++k)
                own[k] = simd::splat(0.0f);
              pair_sweep_detail::scan_range<K>(pair, i + 1, r.row_end, r.row_limit, sums.row, own);
              if (r.up_begin < r.up_end)
                pair_sweep_detail::scan_range<K>(pair, r.up_begin, r.up_end, r.up_limit, sums.below,
                                                 own);
              for (int k = 0; k < K; ++k)
                sums.row[k][i] += simd::sum(own[k]);
            }
          }
        }
      });
}

}  // namespace ooze::detail
