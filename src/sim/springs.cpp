// Springs: adjustment (Clavet et al. 2005 Algorithm 4, with section 5.1's
// elastic springs) and displacements (Algorithm 3), in one pass.
//
// Springs join particles of the same spring material. Each spring is stored
// once, in the row of its end with the lower stable id (particles.hpp), and
// only that end makes it: half the springs of storing both ends, and nothing
// to move when the particles are sorted.
//
// Nothing moves between Algorithm 4 and Algorithm 3, so one pass does both:
// for each spring it finds the partner and the length r once, updates the
// rest length L, and applies D = dt^2 k (1 - L/h)(L - r) to both ends. A new
// spring has L = r and moves nothing this substep.
//
// The pass rewrites every row, in parallel over chunks of whole rows of
// cells, in cell order: a row is read and its new version written by the
// thread that handles its particle, into pages that rows read earlier in the
// pass have freed (spring_rows.hpp), so the springs are not held twice. The
// two equal and opposite halves of D go to both ends in an order that does
// not depend on the thread count: as in pair_sweep.hpp, a particle's terms
// from its own row of cells, the row below and the row above go to three
// accumulators with one writing thread each; the few springs stretched
// across more rows go to a list applied in order afterwards.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "pair_kernels.hpp"
#include "pair_sweep.hpp"
#include "simd.hpp"
#include "world_state.hpp"

namespace ooze::detail {
namespace OOZE_ISA {

namespace {

constexpr size_t kBlock = 2048;
using simd::vfloat;
using simd::vint;

// The candidate ranges of a cell's particles (NeighbourGrid::for_each_neighbour_range).
struct CandidateRanges {
  uint32_t begin[3], end[3];
  int count = 0;
};

// Calls fn(j, r2) for every particle j within h of particle i with which i
// makes a new spring: same material, a higher id (i would own it), no spring
// between them yet (linked[j - window] != stamp), and, if newborn_only, j newborn. All
// of it is tested eight candidates at a time: in a settled plastic material
// nearly every neighbour is linked already, and tested one by one the few new
// ones cost a branch on every neighbour.
template <class Fn>
void for_each_new_partner(const Particles& p, const float* x, const float* y, uint32_t i,
                          const CandidateRanges& ranges, float h2, const uint32_t* linked,
                          uint32_t window, uint32_t stamp, bool newborn_only, Fn&& fn) {
  using vu16 = uint16_t __attribute__((vector_size(16)));
  using vu8 = uint8_t __attribute__((vector_size(8)));
  const vint own_stamp = simd::splat_int(static_cast<int32_t>(stamp));
  const vfloat xi = simd::splat(x[i]), yi = simd::splat(y[i]), h2v = simd::splat(h2);
  const uint32_t* id = p.id.data();
  const uint16_t* material = p.material.data();
  const uint8_t* newborn = p.newborn.data();
  const size_t n = p.size();
  const uint32_t id_i = id[i];
  const vint own_id = simd::splat_int(static_cast<int32_t>(id_i));  // ids are below 2^31
  const uint16_t mat_i = material[i];
  const vint own_material = simd::splat_int(mat_i), zero = simd::splat_int(0);
  for (int range = 0; range < ranges.count; ++range) {
    const uint32_t b = ranges.begin[range], e = ranges.end[range];
    for (uint32_t j0 = b; j0 < e; j0 += simd::kLanes) {
      const vfloat dx = simd::load(x + j0) - xi, dy = simd::load(y + j0) - yi;
      const vfloat r2 = dx * dx + dy * dy;
      vint make = r2 < h2v;
      const bool whole = j0 + simd::kLanes <= n;
      if (whole) {
        vint partner_id;
        vu16 partner_material;
        vint partner_linked;
        vu8 partner_newborn;
        std::memcpy(&partner_id, id + j0, sizeof partner_id);
        std::memcpy(&partner_material, material + j0, sizeof partner_material);
        std::memcpy(&partner_linked, linked + (j0 - window), sizeof partner_linked);
        make &= (partner_id > own_id) &
                (__builtin_convertvector(partner_material, vint) == own_material) &
                (partner_linked != own_stamp);
        if (newborn_only) {
          std::memcpy(&partner_newborn, newborn + j0, sizeof partner_newborn);
          make &= __builtin_convertvector(partner_newborn, vint) != zero;
        }
      }
      uint32_t bits = simd::mask_bits(make);
      if (e - j0 < static_cast<uint32_t>(simd::kLanes)) bits &= (1u << (e - j0)) - 1;
      while (bits) {
        const int k = __builtin_ctz(bits);
        bits &= bits - 1;
        const uint32_t j = j0 + k;
        if (!whole && (id[j] <= id_i || material[j] != mat_i || linked[j - window] == stamp ||
                       (newborn_only && !newborn[j])))
          continue;
        fn(j, r2[k]);
      }
    }
  }
}

// A far partner's half of a displacement, applied after the pass in order.
struct FarTerm {
  uint32_t j;
  float x, y;
};

// What every row of one pass shares.
struct SpringPass {
  const NeighbourPassInputs& in;
  const std::vector<uint32_t>& index_of_id;
  Springs& springs;
  PositionCorrections& out;
  float dt, h, inv_h, h2, dt2;
  const float* x;  // padded copies of the positions, for eight-wide loads
  const float* y;
  // Each particle's displacement from springs owned in its own row of cells,
  // the row below and the row above (see the top of the file): one array of
  // three segments, so that a partner's accumulator is at rows_up n + j and
  // eight of them are gathered and scattered at once.
  float* acc_x[3];
  float* acc_y[3];
  vint segment;                           // n, the length of a segment
  std::vector<std::vector<FarTerm>> far;  // per chunk
};

// One chunk's marks: per particle of the window (its rows of cells and the
// rows next to them, where every neighbour lies), the stamp i + 1 of the
// last particle i linked to it, so marks need no clearing.
struct LinkMarks {
  std::vector<uint32_t> linked;
  uint32_t window = 0;
};

// A particle's material, as local copies: the stores to the rows could alias
// the table, and the compiler would reload it for every spring.
struct SpringMaterial {
  bool plastic;
  float yield_stretch, yield_compress, alpha_stretch, alpha_compress, tear_ratio, k_spring;
  explicit SpringMaterial(const MaterialConstants& m)
      : plastic(m.springs == SpringMode::kPlastic),
        yield_stretch(m.yield_stretch),
        yield_compress(m.yield_compress),
        alpha_stretch(m.alpha_stretch),
        alpha_compress(m.alpha_compress),
        tear_ratio(m.tear_ratio),
        k_spring(m.k_spring) {}
};

// The rows of cells below, at and above a particle's, as index ranges: a
// partner's row by comparisons rather than an integer division per spring.
struct NearbyRows {
  uint32_t below_begin, row_begin, row_end, above_end;
  NearbyRows(const NeighbourGrid& g, int cy)
      : below_begin(g.row_begin(std::max(cy - 1, 0))),
        row_begin(g.row_begin(cy)),
        row_end(g.row_begin(cy + 1)),
        above_end(g.row_begin(cy + 2)) {}
};

// Eight springs of a row: their partners' indices and the pair geometry.
struct SpringBlock {
  vint partner, j, present;
  vfloat dx, dy, r;
};

SpringBlock load_block(const SpringPass& pass, const Springs::Row& row, uint32_t k0, vfloat xi,
                       vfloat yi) {
  const Particles& p = pass.in.p;
  SpringBlock b;
  const vint lane = simd::lane_index(0);
  const vint in_row = lane < simd::splat_int(static_cast<int32_t>(row.count - k0));
  // Rows are padded (Springs::kPadding): plain loads, masked by in_row.
  std::memcpy(&b.partner, row.partner + k0, sizeof b.partner);
  b.partner &= in_row;
  b.j = simd::gather(pass.index_of_id.data(), b.partner, in_row);
  // A partner that was removed has no index.
  b.present = in_row & (b.j != simd::splat_int(-1));
  b.dx = simd::gather(p.x.data(), b.j, b.present) - xi;
  b.dy = simd::gather(p.y.data(), b.j, b.present) - yi;
  b.r = simd::sqrt(b.dx * b.dx + b.dy * b.dy);
  return b;
}

// Alg. 4 lines 6-11: dL = dt alpha sign(r - L) max(0, |r - L| - gamma L), and
// which springs stay: a plastic one up to L = h (lines 13-14), an elastic one
// until torn beyond tear_ratio L.
vint adjust_rest_lengths(const SpringMaterial& m, float dt, float h, vfloat r, vint present,
                         vfloat* rest) {
  vint kept = present;
  if (m.plastic) {
    const vfloat stretched = *rest + dt * m.alpha_stretch * (r - *rest - m.yield_stretch * *rest);
    const vfloat compressed =
        *rest - dt * m.alpha_compress * (*rest - m.yield_compress * *rest - r);
    *rest = simd::select(r > *rest + m.yield_stretch * *rest, stretched,
                         simd::select(r < *rest - m.yield_compress * *rest, compressed, *rest));
    kept &= *rest <= simd::splat(h);
  } else if (m.tear_ratio > 0) {
    kept &= ~(r > m.tear_ratio * *rest);
  }
  return kept;
}

// Alg. 3 line 2: D = dt^2 k_spring (1 - L/h)(L - r) r_ij; half of it (line 3)
// for each end, zero for the springs not kept.
void spring_halves(const SpringPass& pass, const SpringMaterial& m, uint32_t a,
                   const SpringBlock& b, vfloat rest, vint kept, vfloat* half_x, vfloat* half_y) {
  const float coincident = kCoincidentFraction * pass.h;
  const vfloat inv_r = 1.0f / simd::max(b.r, simd::splat(coincident));
  vfloat ux = b.dx * inv_r, uy = b.dy * inv_r;
  const vfloat d = pass.dt2 * m.k_spring * (1.0f - rest * pass.inv_h) * (rest - b.r);
  if (simd::any(kept & (b.r <= simd::splat(coincident)))) {
    // Rare: particles on top of each other get a fixed pair direction.
    for (int l = 0; l < simd::kLanes; ++l) {
      if (!kept[l] || b.r[l] > coincident) continue;
      const Vec2 u = coincident_direction(a, static_cast<uint32_t>(b.partner[l]));
      ux[l] = u.x;
      uy[l] = u.y;
    }
  }
  *half_x = simd::select(kept, 0.5f * d * ux, simd::splat(0.0f));
  *half_y = simd::select(kept, 0.5f * d * uy, simd::splat(0.0f));
}

// The partners' halves, to their accumulators by their rows of cells (below,
// same, above: segments 0, 1, 2 of acc_x and acc_y), eight at once: a row's
// partners differ, so no two lanes add to one accumulator. Partners more than
// a row away go to the chunk's far list.
void add_partner_halves(SpringPass& pass, size_t chunk, const NearbyRows& rows, vint j, vint kept,
                        vfloat half_x, vfloat half_y) {
  const vint at_or_above = j >= simd::splat_int(static_cast<int32_t>(rows.row_begin));
  const vint above = j >= simd::splat_int(static_cast<int32_t>(rows.row_end));
  const vint near = kept & (j >= simd::splat_int(static_cast<int32_t>(rows.below_begin))) &
                    (j < simd::splat_int(static_cast<int32_t>(rows.above_end)));
  const vint slot = j + (at_or_above & pass.segment) + (above & pass.segment);
  simd::scatter(pass.acc_x[0], slot, near, simd::gather(pass.acc_x[0], slot, near) + half_x);
  simd::scatter(pass.acc_y[0], slot, near, simd::gather(pass.acc_y[0], slot, near) + half_y);
  for (uint32_t far_bits = simd::mask_bits(kept & ~near); far_bits; far_bits &= far_bits - 1) {
    const int l = __builtin_ctz(far_bits);
    pass.far[chunk].push_back({static_cast<uint32_t>(j[l]), half_x[l], half_y[l]});
  }
}

// Every present partner is marked linked, kept or not (new springs skip it).
void mark_linked(LinkMarks& marks, vint j, vint present, uint32_t stamp) {
  const vint in_window_index = j - simd::splat_int(static_cast<int32_t>(marks.window));
  const vint in_window =
      present & (in_window_index >= simd::splat_int(0)) &
      (in_window_index < simd::splat_int(static_cast<int32_t>(marks.linked.size())));
  simd::scatter(marks.linked.data(), in_window_index, in_window,
                simd::splat_int(static_cast<int32_t>(stamp)));
}

// Particle i's existing springs, eight at a time: plastic flow of the rest
// length, removal, and the displacement of those kept, which are written to
// out in order. Returns how many were kept.
uint32_t relax_existing_springs(SpringPass& pass, LinkMarks& marks, size_t chunk, uint32_t i,
                                int cy, const Springs::Writer::Slot& out) {
  const Particles& p = pass.in.p;
  const uint32_t a = p.id[i];
  const SpringMaterial m(pass.in.derived.mc[p.material[i]]);
  const NearbyRows rows(pass.in.grid, cy);
  const Springs::Row row = pass.springs.row(a);
  uint32_t out_count = 0;
  const vfloat xi = simd::splat(p.x[i]), yi = simd::splat(p.y[i]);
  vfloat own_x = simd::splat(0.0f), own_y = simd::splat(0.0f);
  for (uint32_t k0 = 0; k0 < row.count; k0 += simd::kLanes) {
    const SpringBlock b = load_block(pass, row, k0, xi, yi);
    vfloat rest = simd::load(row.rest + k0);
    const vint kept = adjust_rest_lengths(m, pass.dt, pass.h, b.r, b.present, &rest);
    vfloat half_x, half_y;
    spring_halves(pass, m, a, b, rest, kept, &half_x, &half_y);
    own_x -= half_x;  // x_i -= D/2 (Alg. 3 line 3)
    own_y -= half_y;
    mark_linked(marks, b.j, b.present, i + 1);
    simd::compress_store(out.partner + out_count, kept, b.partner);
    out_count += simd::compress_store(out.rest + out_count, kept, rest);
    add_partner_halves(pass, chunk, rows, b.j, kept, half_x, half_y);  // x_j += D/2
  }
  pass.acc_x[1][i] += simd::sum(own_x);
  pass.acc_y[1][i] += simd::sum(own_y);
  return out_count;
}

// Rewrites particle i's row: its springs relaxed, then new springs with rest
// length r_ij (Alg. 4 line 5): plastic materials with every neighbour,
// elastic ones only when one of the pair is newborn (5.1). A pair linked at
// the start of the substep is not linked again, even if its spring was just
// removed. L = r: a new spring moves nothing this substep.
void rewrite_row(SpringPass& pass, Springs::Writer& writer, LinkMarks& marks, size_t chunk,
                 uint32_t i, int cy, const CandidateRanges& ranges, uint32_t candidates) {
  const Particles& p = pass.in.p;
  const uint32_t a = p.id[i];
  const MaterialConstants& m = pass.in.derived.mc[p.material[i]];
  if (m.springs == SpringMode::kNone) {
    writer.release_old_row(a);  // a material whose springs were switched off
    writer.close_row(a, 0);
    return;
  }
  const Springs::Writer::Slot out = writer.open_row(pass.springs.row(a).count + candidates);
  uint32_t out_count = relax_existing_springs(pass, marks, chunk, i, cy, out);
  const bool newborn_only = m.springs != SpringMode::kPlastic && !p.newborn[i];
  for_each_new_partner(p, pass.x, pass.y, i, ranges, pass.h2, marks.linked.data(), marks.window,
                       i + 1, newborn_only, [&](uint32_t j, float r2) {
                         out.partner[out_count] = p.id[j];
                         out.rest[out_count++] = std::sqrt(r2);
                       });
  // The old row is read: its page may go to the next rows written.
  writer.release_old_row(a);
  writer.close_row(a, out_count);
}

// Rewrites the rows of the particles in chunk c's rows of cells.
void rewrite_chunk(SpringPass& pass, Springs::Writer& writer, LinkMarks& marks,
                   const std::vector<int>& cut, size_t c) {
  const NeighbourGrid& g = pass.in.grid;
  marks.window = g.row_begin(std::max(cut[c] - 1, 0));
  marks.linked.assign(g.row_begin(cut[c + 1] + 1) - marks.window + simd::kLanes,
                      0);  // + eight-wide loads
  for (int cy = cut[c]; cy < cut[c + 1]; ++cy)
    for (int cx = 0; cx < g.nx(); ++cx) {
      const uint32_t cell = static_cast<uint32_t>(cy * g.nx() + cx);
      if (g.cell_begin(cell) == g.cell_end(cell)) continue;
      CandidateRanges ranges;
      uint32_t candidates = 0;  // at most this many new springs per particle
      g.for_each_neighbour_range(cx, cy, [&](uint32_t b, uint32_t e) {
        ranges.begin[ranges.count] = b;
        ranges.end[ranges.count++] = e;
        candidates += e - b;
      });
      for (uint32_t i = g.cell_begin(cell); i < g.cell_end(cell); ++i)
        rewrite_row(pass, writer, marks, c, i, cy, ranges, candidates);
    }
}

void clear_accumulators(SpringPass& pass, size_t n) {
  pass.in.pool.parallel_for(0, n, 8 * kBlock, [&](size_t begin, size_t end) {
    for (int k = 0; k < 3; ++k) {
      std::fill(pass.acc_x[k] + begin, pass.acc_x[k] + end, 0.0f);
      std::fill(pass.acc_y[k] + begin, pass.acc_y[k] + end, 0.0f);
    }
  });
}

// disp = the three accumulators, then the far terms in order.
void combine_displacements(SpringPass& pass, size_t n) {
  PositionCorrections& out = pass.out;
  pass.in.pool.parallel_for(0, n, 8 * kBlock, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      out.disp_x[i] = pass.acc_x[1][i] + (pass.acc_x[0][i] + pass.acc_x[2][i]);
      out.disp_y[i] = pass.acc_y[1][i] + (pass.acc_y[0][i] + pass.acc_y[2][i]);
    }
  });
  for (const std::vector<FarTerm>& terms : pass.far)
    for (const FarTerm& term : terms) {
      out.disp_x[term.j] += term.x;
      out.disp_y[term.j] += term.y;
    }
}

// The pass's padded positions and accumulators (acc_x and acc_y: 3n each,
// borrowed by the caller), and its displacements sized.
SpringPass start_pass(const NeighbourPassInputs& in, const std::vector<uint32_t>& index_of_id,
                      Springs& springs, PaddedParticles& padded, PositionCorrections& out,
                      float* acc_x, float* acc_y, float dt, size_t chunks) {
  const size_t n = in.n();
  padded_copies(in.pool,
                {{&in.p.x, &padded.x, kPaddingPosition}, {&in.p.y, &padded.y, kPaddingPosition}});
  out.disp_x.resize(n);
  out.disp_y.resize(n);
  const float h = in.settings.h;
  return {in,
          index_of_id,
          springs,
          out,
          dt,
          h,
          1.0f / h,
          h * h,
          dt * dt,
          padded.x.data(),
          padded.y.data(),
          {acc_x, acc_x + n, acc_x + 2 * n},
          {acc_y, acc_y + n, acc_y + 2 * n},
          simd::splat_int(static_cast<int32_t>(n)),
          std::vector<std::vector<FarTerm>>(chunks)};
}

}  // namespace

void relax_springs(const NeighbourPassInputs& in, const std::vector<uint32_t>& index_of_id,
                   Springs& springs, PaddedParticles& padded, ScratchArena& arena,
                   PositionCorrections& out, float dt) {
  const size_t n = in.n();
  const std::vector<int> cut = row_chunks(in.grid);
  const size_t chunks = cut.size() - 1;
  ScratchArena::Lease accumulators(arena, 2, 3 * n);
  SpringPass pass = start_pass(in, index_of_id, springs, padded, out, accumulators[0],
                               accumulators[1], dt, chunks);
  clear_accumulators(pass, n);
  std::vector<size_t> chunk_total(chunks, 0);
  in.pool.parallel_for(0, chunks, 1, [&](size_t first_chunk, size_t end_chunk) {
    LinkMarks marks;
    Springs::Writer writer(springs);
    for (size_t c = first_chunk; c < end_chunk; ++c) {
      const size_t written_before = writer.written();
      rewrite_chunk(pass, writer, marks, cut, c);
      chunk_total[c] = writer.written() - written_before;
    }
  });
  size_t total = 0;
  for (size_t t : chunk_total)
    total += t;
  springs.end_pass(total);
  combine_displacements(pass, n);
}

}  // namespace OOZE_ISA
}  // namespace ooze::detail
