// The body boundary as ghost particles (BodyBoundaryModel::kGhosts,
// docs/MODEL.md section 13): each body holds the fluid's rest lattice inside
// it within h of its surface, fixed in the body's frame. A ghost has a
// density of its own, the kernel sums over the lattice inside the body (fixed,
// computed once) plus those over the fluid particles near it, and from it a
// pressure by the fluid neighbour's own law. Each (particle, ghost) pair is
// then a pair of Algorithm 2 with both pressures, the particle taking half of
// D_ij as within one material (lines 18-20), and the body the other half's
// reaction. So the boundary is the gradient of the relaxation's energy, as the
// pass among particles is (MODEL.md section 4), which the table of
// body_boundary.cpp, pushing with the particle's pressures alone, is not:
// under the softened pressure a pool with a body held in it boils beside the
// table and is at rest beside the ghosts.
//
// A fixed pair repulsion takes back (1 - body_cohesion) of the pair's pull at
// rest, as between materials (cohesion_repulsion in world_state.hpp): it sets
// how well the fluid wets the body.
//
// Every loop visits the pairs (particle in cell a, ghost in cell b) with b in
// the fluid grid's neighbourhood of a, the same set from either side, in the
// order of the sorted arrays: the result is the same for any thread count.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "body_engine.hpp"
#include "ooze/portable_math.hpp"
#include "ooze/thread_pool.hpp"
#include "world_state.hpp"

namespace ooze::detail {

namespace {

constexpr size_t kGrain = 256;

struct PairWeight {
  float a = 0;           // 1 - q, 0 beyond h
  float ux = 0, uy = 0;  // unit vector from the particle to the ghost
};

PairWeight pair_weight(float dx, float dy, float h, float inv_h) {
  const float r2 = dx * dx + dy * dy;
  PairWeight w;
  if (r2 >= h * h || r2 <= 0) return w;
  const float r = std::sqrt(r2);
  w.a = 1.0f - r * inv_h;
  w.ux = dx / r;
  w.uy = dy / r;
  return w;
}

// The pair's D_ij for particle i of material m (Alg. 2 line 18) with the
// pass's pressures of i and the ghost's by m's law, both scaled by i's
// normalisation; the particle moves by half of it, away from the ghost.
float ghost_pair_term(const NeighbourPassInputs& in, const PassPressureArrays& pressures, size_t i,
                      const GhostParticles& ghosts, size_t g, float a, float dt2) {
  const MaterialConstants& m = in.derived.mc[in.p.material[i]];
  const float scale = pressures.strength ? pressures.strength[i] : 1.0f;
  const float p_ghost = scale * relaxation_pressure(m, ghosts.density[g]);  // line 11
  const float p_near_ghost = scale * m.k_near * ghosts.near_density[g];     // line 12
  float d = dt2 * ((pressures.pressure[i] + p_ghost) * a +
                   (pressures.pressure_near[i] + p_near_ghost) * a * a);
  const size_t mi = in.p.material[i];
  if (d < 0) d *= in.derived.pair_attraction[mi * in.nmat() + mi];
  const float cohesion = in.settings.relaxation.body_cohesion;
  if (cohesion < 1.0f) {
    // The pair's pull at rest, both at the rest density: its shortfall from
    // full cohesion is taken back by a fixed repulsion.
    const float rest_d = 2 * dt2 * scale *
                         (relaxation_pressure(m, in.derived.rest_density) * a +
                          m.k_near * in.derived.rest_near_density * a * a);
    d += cohesion_repulsion(1.0f - cohesion, rest_d);
  }
  return d;
}

// Calls fn(g) for the ghosts in the fluid grid's neighbourhood of particle i.
template <class Fn>
void for_each_ghost_near(const NeighbourGrid& fluid_grid, const GhostParticles& ghosts, size_t i,
                         Fn&& fn) {
  ghosts.grid.for_each_neighbour_range(fluid_grid.particle_cell(i), [&](uint32_t b, uint32_t e) {
    for (uint32_t g = b; g < e; ++g)
      fn(g);
  });
}

// Calls fn(j) for the particles in the fluid grid's neighbourhood of ghost g.
template <class Fn>
void for_each_particle_near(const NeighbourGrid& fluid_grid, const GhostParticles& ghosts, size_t g,
                            Fn&& fn) {
  fluid_grid.for_each_neighbour_range(ghosts.grid.particle_cell(g), [&](uint32_t b, uint32_t e) {
    for (uint32_t j = b; j < e; ++j)
      fn(j);
  });
}

void place_ghosts(const NeighbourPassInputs& in, const BodyEngine& engine, GhostParticles& out) {
  out.x.clear();
  out.y.clear();
  out.body.clear();
  out.density.clear();
  out.near_density.clear();
  for (size_t k = 0; k < engine.size(); ++k) {
    const b2Body* body = engine.body(k);
    const float px = body->GetPosition().x, py = body->GetPosition().y;
    const float c = portable_cos(body->GetAngle()), s = portable_sin(body->GetAngle());
    const BodyGhostLattice& lattice = in.derived.body_ghosts[k];
    for (size_t g = 0; g < lattice.local.size(); ++g) {
      const Vec2 l = lattice.local[g];
      out.x.push_back(px + c * l.x - s * l.y);
      out.y.push_back(py + s * l.x + c * l.y);
      out.body.push_back(static_cast<int>(k));
      out.density.push_back(lattice.self_density[g]);
      out.near_density.push_back(lattice.self_near_density[g]);
    }
  }
}

// Sorts the ghosts into cells of the fluid grid's geometry (configured as
// rebuild_derived configures it), so that a cell index means the same cell
// in both.
void sort_ghosts(const NeighbourPassInputs& in, GhostParticles& ghosts) {
  const NeighbourGrid& fluid = in.grid;
  if (ghosts.grid.nx() != fluid.nx() || ghosts.grid.ny() != fluid.ny() ||
      ghosts.grid.cell_size() != fluid.cell_size())
    ghosts.grid.configure(in.settings.width, in.settings.height, in.settings.h);
  ghosts.grid.sort(ghosts.x.data(), ghosts.y.data(), ghosts.size(), ghosts.order);
  for (std::vector<float>* a : {&ghosts.x, &ghosts.y, &ghosts.density, &ghosts.near_density}) {
    ghosts.scratch.resize(a->size());
    for (size_t g = 0; g < a->size(); ++g)
      ghosts.scratch[g] = (*a)[ghosts.order[g]];
    a->swap(ghosts.scratch);
  }
  ghosts.body_scratch.resize(ghosts.size());
  for (size_t g = 0; g < ghosts.size(); ++g)
    ghosts.body_scratch[g] = ghosts.body[ghosts.order[g]];
  ghosts.body.swap(ghosts.body_scratch);
}

}  // namespace

namespace {

// The lattice points (i + 1/2, j + 1/2) s of the body's frame inside its own
// surface and less than 2 h deep: in each row j, at most two runs of i (a
// convex body's depth rises and falls once along a line), and the points
// less than h deep, the ghosts that meet the fluid, with their (i, j).
struct LatticeBand {
  struct Run {
    int first = 0, last = -1;  // empty when last < first
  };
  int lowest_row = 0;
  std::vector<std::array<Run, 2>> runs;  // by row - lowest_row
  std::vector<std::pair<int, int>> meeting;
};

// Each row is scanned in from both ends of its extent until the depth
// reaches 2 h, so the work is the band's points, not the body's area.
LatticeBand lattice_band(const BodyShape& surface, float s, float h) {
  LatticeBand band;
  const int rows = static_cast<int>(std::ceil(surface.reach() / s)) + 1;
  band.lowest_row = -rows;
  band.runs.resize(2 * static_cast<size_t>(rows));
  for (int j = -rows; j < rows; ++j) {
    const float y = (static_cast<float>(j) + 0.5f) * s;
    float x0, x1;
    if (!surface.row_extent(y, &x0, &x1)) continue;
    std::array<LatticeBand::Run, 2>& runs = band.runs[static_cast<size_t>(j + rows)];
    std::vector<std::pair<int, int>> right_side;
    // Visits point i of the row: false once it is 2 h deep.
    auto visit = [&](int i, LatticeBand::Run& run, std::vector<std::pair<int, int>>& meeting) {
      Vec2 normal;
      const float depth = -surface.distance({(static_cast<float>(i) + 0.5f) * s, y}, &normal);
      if (depth >= 2 * h) return false;
      if (depth > 0) {
        run.first = std::min(run.first, i);
        run.last = std::max(run.last, i);
        if (depth < h) meeting.emplace_back(i, j);
      }
      return true;
    };
    const int first = static_cast<int>(std::floor(x0 / s - 0.5f));
    const int last = static_cast<int>(std::ceil(x1 / s - 0.5f));
    runs[0] = {last + 1, first - 1};
    runs[1] = {last + 1, first - 1};
    int left = first;
    while (left <= last && visit(left, runs[0], band.meeting))
      ++left;
    for (int right = last; right > left && visit(right, runs[1], right_side); --right) {
    }
    band.meeting.insert(band.meeting.end(), right_side.rbegin(), right_side.rend());
  }
  return band;
}

// Sums over the lattice offsets (di, dj) within h of (1 - q)^2 and (1 - q)^3
// along each row dj, cumulative in di, the offset (0, 0) left out: a run's
// share of a point's kernel sums is a difference of two of them.
struct OffsetSums {
  int reach = 0;
  std::vector<double> density, near_density;  // (2 reach + 1) rows of 2 reach + 2

  OffsetSums(float s, float h) : reach(static_cast<int>(std::ceil(h / s))) {
    const size_t width = 2 * static_cast<size_t>(reach) + 2;
    density.assign((2 * static_cast<size_t>(reach) + 1) * width, 0.0);
    near_density.assign(density.size(), 0.0);
    for (int dj = -reach; dj <= reach; ++dj)
      for (int di = -reach; di <= reach; ++di) {
        const double q = s * std::sqrt(static_cast<double>(di * di + dj * dj)) / h;
        const double a = (q < 1 && (di != 0 || dj != 0)) ? 1 - q : 0;
        const size_t k = static_cast<size_t>(dj + reach) * width + static_cast<size_t>(di + reach);
        density[k + 1] = density[k] + a * a;
        near_density[k + 1] = near_density[k] + a * a * a;
      }
  }
  // The sums over offsets di in [lo, hi] of row dj (clipped to the reach).
  void add_run(int dj, int lo, int hi, double* rho, double* rho_near) const {
    lo = std::max(lo, -reach);
    hi = std::min(hi, reach);
    if (lo > hi) return;
    const size_t row = static_cast<size_t>(dj + reach) * (2 * static_cast<size_t>(reach) + 2);
    const size_t a = row + static_cast<size_t>(lo + reach),
                 b = row + static_cast<size_t>(hi + reach) + 1;
    *rho += density[b] - density[a];
    *rho_near += near_density[b] - near_density[a];
  }
};

}  // namespace

BodyGhostLattice build_body_ghosts(const BodyDef& def, const WorldSettings& set) {
  const float s = set.spacing, h = set.h;
  // A box whose half-extents are whole spacings has its rows s/2, 3s/2, ...
  // below each side, as the fluid's rows lie above it.
  const LatticeBand band = lattice_band(BodyShape(def, 0.0f), s, h);
  const OffsetSums sums(s, h);
  BodyGhostLattice out;
  for (const auto& [i, j] : band.meeting) {
    double rho = 0, rho_near = 0;
    for (int dj = -sums.reach; dj <= sums.reach; ++dj) {
      const int row = j + dj - band.lowest_row;
      if (row < 0 || row >= static_cast<int>(band.runs.size())) continue;
      for (const LatticeBand::Run& run : band.runs[static_cast<size_t>(row)])
        sums.add_run(dj, run.first - i, run.last - i, &rho, &rho_near);
    }
    out.local.push_back({(static_cast<float>(i) + 0.5f) * s, (static_cast<float>(j) + 0.5f) * s});
    out.self_density.push_back(static_cast<float>(rho));
    out.self_near_density.push_back(static_cast<float>(rho_near));
  }
  return out;
}

BodyGhostLattice body_ghosts_if_used(const BodyDef& def, const WorldSettings& set) {
  if (set.relaxation.body_boundary != BodyBoundaryModel::kGhosts) return {};
  return build_body_ghosts(def, set);
}

double ghost_count_bound(const BodyDef& def, const WorldSettings& set) {
  if (set.relaxation.body_boundary != BodyBoundaryModel::kGhosts) return 0;
  // The band within 2 h inside a convex outline is at most perimeter x 2 h;
  // and each row of the lattice costs a scan.
  const BodyShape surface(def, 0.0f);
  const double s = set.spacing;
  return surface.perimeter() * 2.0 * set.h / (s * s) + 2.0 * surface.reach() / s;
}

void find_body_ghosts(const NeighbourPassInputs& in, const BodyEngine& engine,
                      GhostParticles& ghosts) {
  place_ghosts(in, engine, ghosts);
  sort_ghosts(in, ghosts);
  ghosts.impulse_x.assign(ghosts.size(), 0.0f);
  ghosts.impulse_y.assign(ghosts.size(), 0.0f);
  const float h = in.settings.h, inv_h = 1.0f / h;
  const float* x = in.p.x.data();
  const float* y = in.p.y.data();
  // Each ghost's density adds its fluid neighbours' (Alg. 2 lines 8-9).
  in.pool.parallel_for(0, ghosts.size(), kGrain, [&](size_t begin, size_t end) {
    for (size_t g = begin; g < end; ++g) {
      float rho = 0, rho_near = 0;
      for_each_particle_near(in.grid, ghosts, g, [&](uint32_t j) {
        const float a = pair_weight(ghosts.x[g] - x[j], ghosts.y[g] - y[j], h, inv_h).a;
        rho += a * a;
        rho_near += a * a * a;
      });
      ghosts.density[g] += rho;
      ghosts.near_density[g] += rho_near;
    }
  });
}

void add_ghost_density(const NeighbourPassInputs& in, const GhostParticles& ghosts, size_t i,
                       float* rho, float* rho_near) {
  const float h = in.settings.h, inv_h = 1.0f / h;
  const float xi = in.p.x[i], yi = in.p.y[i];
  float sum = 0, sum_near = 0;
  for_each_ghost_near(in.grid, ghosts, i, [&](uint32_t g) {
    const float a = pair_weight(ghosts.x[g] - xi, ghosts.y[g] - yi, h, inv_h).a;
    sum += a * a;           // Alg. 2 line 8
    sum_near += a * a * a;  // line 9
  });
  *rho += sum;
  *rho_near += sum_near;
}

Vec2 ghost_displacement(const NeighbourPassInputs& in, const GhostParticles& ghosts, size_t i,
                        const PassPressureArrays& pressures, float dt2) {
  const float h = in.settings.h, inv_h = 1.0f / h;
  const float xi = in.p.x[i], yi = in.p.y[i];
  Vec2 push{0, 0};
  for_each_ghost_near(in.grid, ghosts, i, [&](uint32_t g) {
    const PairWeight w = pair_weight(ghosts.x[g] - xi, ghosts.y[g] - yi, h, inv_h);
    if (w.a <= 0) return;
    const float half = 0.5f * ghost_pair_term(in, pressures, i, ghosts, g, w.a, dt2);
    push.x -= half * w.ux;  // Alg. 2 line 20: i moves away from the ghost
    push.y -= half * w.uy;
  });
  return push;
}

void ghost_reactions(const NeighbourPassInputs& in, GhostParticles& ghosts,
                     const PassPressureArrays& pressures, float dt2, float dt) {
  const float h = in.settings.h, inv_h = 1.0f / h, inv_dt = 1.0f / dt;
  const float* x = in.p.x.data();
  const float* y = in.p.y.data();
  in.pool.parallel_for(0, ghosts.size(), kGrain, [&](size_t begin, size_t end) {
    for (size_t g = begin; g < end; ++g) {
      float jx = 0, jy = 0;
      for_each_particle_near(in.grid, ghosts, g, [&](uint32_t i) {
        const PairWeight w = pair_weight(ghosts.x[g] - x[i], ghosts.y[g] - y[i], h, inv_h);
        if (w.a <= 0) return;
        // The particle's momentum change is m_i (-half u) / dt; the body gets
        // the opposite.
        const float half = 0.5f * ghost_pair_term(in, pressures, i, ghosts, g, w.a, dt2);
        const float mass = in.derived.mc[in.p.material[i]].mass;
        jx += mass * half * w.ux * inv_dt;
        jy += mass * half * w.uy * inv_dt;
      });
      ghosts.impulse_x[g] = jx;
      ghosts.impulse_y[g] = jy;
    }
  });
}

void apply_ghost_reactions(const GhostParticles& ghosts, const std::vector<BodyState>& bodies,
                           BodyEngine& engine) {
  BodyImpulses impulses(bodies.size());
  for (size_t g = 0; g < ghosts.size(); ++g)
    impulses.add(engine, static_cast<size_t>(ghosts.body[g]), ghosts.x[g], ghosts.y[g],
                 b2Vec2(ghosts.impulse_x[g], ghosts.impulse_y[g]));
  impulses.apply(bodies, engine);
}

}  // namespace ooze::detail
