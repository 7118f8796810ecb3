// Everything a World holds. Internal to the library (and its tests).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "body_shape.hpp"
#include "neighbour_grid.hpp"
#include "ooze/portable_math.hpp"
#include "ooze/thread_pool.hpp"
#include "ooze/world.hpp"
#include "particles.hpp"
#include "spring_rows.hpp"

namespace ooze::detail {

class BodyEngine;

// Kernel sums of the lattice continued into a body, for boundary handling next to it, tabulated
// against the distance d in [0, h] from the surface (body_boundary.cpp).
struct BoundaryTable {
  static constexpr int kSize = 64;
  float step = 0;
  float density[kSize] = {}, near_density[kSize] = {}, push[kSize] = {}, near_push[kSize] = {};
  static float lookup(const float* table, float step, float d) {
    const float u = d / step;
    const int k = static_cast<int>(u);
    if (k >= kSize - 1) return 0.0f;
    const float f = u - static_cast<float>(k);
    return table[k] + f * (table[k + 1] - table[k]);
  }
};

// One body's ghost particles in its own frame (body_ghosts.cpp): the rest
// lattice inside it within h of its surface, and each ghost's kernel sums over
// the lattice inside it within 2 h, which a fluid neighbour adds to.
struct BodyGhostLattice {
  std::vector<Vec2> local;
  std::vector<float> self_density, self_near_density;
};

// Per-material solver constants derived from a Material, h and the spacing
// (the SI-to-solver conversions of docs/MODEL.md section 3).
struct MaterialConstants {
  float mass = 0;           // kg per metre of depth
  float k = 0, k_near = 0;  // pressure stiffness, m/s^2 per unit of kernel density
  float rho0 = 0;           // zero of the pressure P = k (rho - rho0), kernel density units
  float sigma = 0;          // linear viscosity, 1/s
  float beta = 0;           // quadratic viscosity, s/m
  SpringMode springs = SpringMode::kNone;
  float k_spring = 0;  // 1/s^2
  float yield_stretch = 0, yield_compress = 0;
  float alpha_stretch = 0, alpha_compress = 0;  // 1/s
  float tear_ratio = 0;
  float friction = 0, stickiness = 0, stick_distance = 0;
  // AttractionLaw::kPressure: below rho_soften the pressure's slope is
  // tension k (0: the pressure is the paper's at every density).
  float rho_soften = 0, tension = 1;
};

// Alg. 2 line 11, P = k (rho - rho0), and with AttractionLaw::kPressure the
// slope t k below the lattice density: P = k (rho_l - rho0) + t k (rho - rho_l).
// Either is a function of the particle's own density, so the pass stays the
// gradient of sum_i (h / 4) integral P d rho (docs/MODEL.md section 4).
inline float relaxation_pressure(const MaterialConstants& m, float rho) {
  if (rho >= m.rho_soften) return m.k * (rho - m.rho0);
  return m.k * ((m.rho_soften - m.rho0) + m.tension * (rho - m.rho_soften));
}

// How fast a particle's own pressures change its density and near-density in
// a relaxation pass, per dt^2 (docs/MODEL.md section 9): pushing its
// neighbours apart by D = dt^2 (P (1-q) + P_near (1-q)^2) lowers rho by
// dt^2 / h sum 2 (1-q) D / dt^2 and rho_near by dt^2 / h sum 3 (1-q)^2 D / dt^2.
// That is a 2 x 2 system in (P, P_near) whose largest rate is at most its
// largest row sum, with sum (1-q)^4 <= rho_near.
inline float pressure_response(const MaterialConstants& m, float rho, float rho_near, float inv_h) {
  return std::max(2 * m.k * (rho + rho_near), 6 * m.k_near * rho_near) * inv_h;
}

// The normalised relaxation's scale of the pressures, 1 / relaxation_softening
// (dt^2 kappa) (docs/MODEL.md section 9). Up to kPapersPassLimit the pass is
// the paper's: in the dam break at spacing 0.01 it blows up at 16 substeps per
// step (dt^2 kappa = 0.54) and at 20 (0.35) it keeps the density error of 30.
// Beyond, the excess is scaled down so that a pass does not overshoot: a
// particle's density is moved by its own pressure and by its neighbours',
// which overlap it. The coupling 4 is the smallest with which the released
// tank's energy never rises, down to 8 substeps (MODEL.md section 9, item 3).
constexpr float kPapersPassLimit = 0.35f;
constexpr float kJacobiCoupling = 4.0f;
inline float relaxation_softening(float dt2_kappa) {
  return 1.0f + kJacobiCoupling * std::max(0.0f, dt2_kappa - kPapersPassLimit);
}

// Each material's pressure and near-pressure at rest on the lattice, as a
// pass at dt applies them (normalised at the lattice's densities), and each
// particle's R_i and R_near_i: its material's, times its pressure mass where
// the pair's term is an impulse (pressure masses). The cohesion's fixed
// repulsion is (1 - cohesion) of the pull they give a pair, the pull the
// pair's term would give at rest.
struct RestPairPressures {
  std::vector<float> pressure, pressure_near;  // per material
  std::vector<float> force, force_near;        // per particle, padded with zeros
  // (R_i + R_j)(1 - q) + (R_near_i + R_near_j)(1 - q)^2 of the pair (i, j), a = 1 - q.
  float pair_term(size_t i, size_t j, float a) const {
    return (force[i] + force[j]) * a + (force_near[i] + force_near[j]) * a * a;
  }
};
// The cohesion's fixed pair repulsion, added to a pair's D_ij (or J_ij): the
// shortfall of the pair's net pull at rest, rest_d = (dt^2 or dt^2 / 2)
// ((R_i + R_j)(1 - q) + (R_near_i + R_near_j)(1 - q)^2) where negative. It
// depends on the distance alone, so it is a pair potential's force and gives
// the fluids no energy (MODEL.md section 4).
inline float cohesion_repulsion(float shortfall, float rest_d) {
  return shortfall * std::max(0.0f, -rest_d);
}

// The mass a particle's pressures act with where materials mix (MODEL.md
// section 4, "Fluids of different densities"): the denominator of
// position-based fluids (Macklin and Mueller 2013, eq. 9) with each gradient
// weighted by its particle's inverse mass, sum_k w_k |grad_k rho_i|^2, over
// the same sum with unit weights. The density rho_i = sum_j (1 - q)^2 has
// grad_j rho_i proportional to (1 - q) r_ij_hat and grad_i rho_i to their sum
// g_i, so with weighted_density = sum_j (1 - q)^2 / m_j
//     M_i = (|g_i|^2 + rho_i) / (|g_i|^2 / m_i + weighted_density).
// It is m for a particle among its own kind, and the pressure M_i P_i is then
// continuous across an interface (an impulse, which each side takes over its
// own mass: Archimedes' force on a light particle in a heavy fluid), while a
// particle's pressure changes its own density as fast as in one material, so
// the normalisation's bound (pressure_response) holds unchanged.
inline float relaxation_pressure_mass(float mass_i, float rho_pairs, float weighted_density,
                                      float gradient2) {
  const float denominator = gradient2 / mass_i + weighted_density;
  return denominator > 0 ? (gradient2 + rho_pairs) / denominator : mass_i;
}

// An obstacle as the solver sees it: a box (segments become thin boxes) or a
// circle, already grown by the particle collision radius.
struct ObstacleShape {
  bool is_circle = false;
  Vec2 center;
  Vec2 axis{1.0f, 0.0f};                 // box local x axis
  Vec2 half{0.0f, 0.0f};                 // box half extents incl. collision radius
  float radius = 0;                      // circle radius incl. collision radius
  float friction = -1, stickiness = -1;  // < 0: the material's
};

struct SourceState {
  double accumulator = 0;  // fractional particles owed
  int64_t emitted = 0;
};

// What a world is made of, by lifetime. A pass reads the definition and the
// derived constants, changes the dynamic state, and keeps its working arrays
// in its own scratch (PassScratch) or borrows them for its duration
// (ScratchArena).

// The definition: what the scene set up; saved, changed only by the user.
struct WorldDefinition {
  WorldSettings settings;
  std::vector<Material> materials;
  std::vector<float> cohesion;  // materials x materials, symmetric, as configured (default 1)
  std::vector<Obstacle> obstacles;
  std::vector<Source> sources;
  std::vector<Drain> drains;
};

// The dynamic state: what the step advances; saved, so that a loaded world
// continues bit for bit.
struct DynamicState {
  std::vector<SourceState> source_state;
  std::vector<BodyState> bodies;
  Particles p;
  Springs springs;
  uint32_t next_id = 0;
  double time = 0;
  int64_t steps = 0;
  int last_substeps = 0;
  uint64_t rng = 0x9E3779B97F4A7C15ull;
  bool cap_reported = false;
  bool failed = false;
  Failure failure;
};

// How this world is being run, and what the user does to it between steps:
// not saved.
struct RunContext {
  std::unique_ptr<BodyEngine> engine;  // Box2D, rebuilt from `bodies` every step
  UserForce user_force;
  BodyGrab body_grab;
  std::vector<std::string> messages;
  int threads = 0;
  std::unique_ptr<ThreadPool> pool;
  std::vector<double> stage_ms;  // per entry of the stage table (substep.hpp)
  int64_t timed_substeps = 0;
};

// Constants derived from the definition by rebuild_derived().
struct DerivedConstants {
  std::vector<MaterialConstants> mc;
  std::vector<float> pair_sigma, pair_beta;  // materials x materials
  // The factor a pair's net attraction is scaled by: min(tension_a,
  // tension_b), times cohesion(a, b) with RelaxationPolicy::cohesion_repulsion
  // off. With it on, the cohesion's shortfall min(tension_a, tension_b)
  // (1 - cohesion(a, b)) of the rest state's pull, which a fixed pair
  // repulsion takes back (cohesion_repulsion below). With
  // AttractionLaw::kPressure the tension is in the pressures instead, and
  // counts as 1 here.
  std::vector<float> pair_attraction;
  std::vector<float> pair_cohesion_shortfall;
  bool any_cohesion_shortfall = false;
  std::vector<ObstacleShape> shapes;
  std::vector<BodyShape> body_shapes;  // each body grown by the collision radius
  // With BodyBoundaryModel::kGhosts, each body's ghost lattice (body_ghosts.cpp).
  std::vector<BodyGhostLattice> body_ghosts;
  BoundaryTable boundary_table;
  float rest_density = 1, rest_near_density = 1;
  int rest_neighbours = 0;
  float collision_radius = 0;
  bool any_springs = false, any_viscosity = false;
};

// Fills out with each material's rest pair pressures (RestPairPressures above).
// force and force_near are sized for n particles and padding zeros past them;
// the density pass fills the first n.
inline void rest_pair_pressures(const DerivedConstants& d, const RelaxationPolicy& policy,
                                float dt2, float inv_h, size_t n, size_t padding,
                                RestPairPressures* out) {
  const size_t nm = d.mc.size();
  out->pressure.resize(nm);
  out->pressure_near.resize(nm);
  for (std::vector<float>* per_particle : {&out->force, &out->force_near}) {
    per_particle->resize(n + padding);
    std::fill(per_particle->begin() + n, per_particle->end(), 0.0f);
  }
  for (size_t m = 0; m < nm; ++m) {
    const MaterialConstants& c = d.mc[m];
    const float scale =
        1.0f / (policy.normalised
                    ? relaxation_softening(
                          dt2 * pressure_response(c, d.rest_density, d.rest_near_density, inv_h))
                    : 1.0f);
    out->pressure[m] = scale * relaxation_pressure(c, d.rest_density);  // Alg. 2 line 11 at rest
    out->pressure_near[m] = scale * c.k_near * d.rest_near_density;     // line 12
  }
}

// Arrays lent to a pass for as long as it runs, on the thread that runs the
// substep, last borrowed first returned (as Box2D's stack allocator): a pass
// names what it borrows, and no array carries one pass's meaning into the next.
// The arrays keep their capacity, so a substep allocates nothing once warm;
// their contents are whatever the last borrower left.
class ScratchArena {
 public:
  // No array lent: true between passes.
  bool idle() const { return top_ == 0; }

  class Lease {
   public:
    Lease(ScratchArena& arena, size_t count, size_t n)
        : arena_(arena), first_(arena.top_), count_(count) {
      if (arena.arrays_.size() < first_ + count) arena.arrays_.resize(first_ + count);
      for (size_t k = 0; k < count; ++k)
        arena.arrays_[first_ + k].resize(n);
      arena.top_ += count;
    }
    ~Lease() { arena_.top_ -= count_; }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    float* operator[](size_t k) const { return arena_.arrays_[first_ + k].data(); }

   private:
    ScratchArena& arena_;
    size_t first_, count_;
  };

 private:
  std::vector<std::vector<float>> arrays_;
  size_t top_ = 0;
};

// The displacement of the current pass, and the sum of all position
// corrections since the prediction (see apply_displacements).
struct PositionCorrections {
  std::vector<float> disp_x, disp_y, corr_x, corr_y;
};

// The velocity changes of the viscosity pass, not yet applied.
struct VelocityChanges {
  std::vector<float> dvx, dvy;
};

// Copies of the particles' arrays with simd::kLanes of padding, for the
// eight-wide loads of the neighbour loops (padded_copies). Each pass that
// loads them fills the ones it reads.
struct PaddedParticles {
  std::vector<float> x, y, vx, vy, mass;
};

// The body boundary (find_body_boundaries): per particle, the nearest body
// within h - s/2 (-1: none), the distance to its surface, the outward normal
// there, and the boundary displacement the relaxation gave it. Empty in a
// world without bodies.
// With BodyBoundaryModel::kGhosts the ghosts of every body instead
// (find_body_ghosts): placed in the world and sorted by the fluid's cells,
// each one's body, its density and near-density, and the impulse the fluid
// gave it in the last pass.
struct GhostParticles {
  NeighbourGrid grid;
  std::vector<uint32_t> order;
  std::vector<float> x, y, density, near_density, impulse_x, impulse_y;
  std::vector<int> body;
  std::vector<float> scratch;  // for the sort's permutation
  std::vector<int> body_scratch;
  size_t size() const { return x.size(); }
};
struct BodyBoundary {
  std::vector<int> body;
  std::vector<float> distance, nx, ny, push_x, push_y;
  bool uses_ghosts = false;
  GhostParticles ghosts;
  bool empty() const { return body.empty() && !uses_ghosts; }
};

// The relaxation's pressures (holding the densities until the pressures
// replace them), the pressures its iterations have applied so far in this
// substep, and the last iteration's increments of them (for the Chebyshev
// acceleration).
struct RelaxationScratch {
  std::vector<float> pressure, pressure_near;
  std::vector<float> pressure_force, pressure_force_near;  // times the pressure mass
  std::vector<float> applied_pressure, applied_pressure_near;
  std::vector<float> last_increment, last_increment_near;
  // Each particle's strength in the substep's first pass: the normalisation's
  // scale of its pressures, 1 / relaxation_softening (1 for the paper's pass).
  // World::relaxation_strength reports their mean.
  std::vector<float> strength;
  RestPairPressures rest_pair_pressures;  // for the cohesion's fixed repulsion
};

// The coarse density projection (density_projection.cpp): the points the
// solids lend their volume through, the fluid cells' linear system, and per
// grid cell the fill, the mean inverse mass and the potential, which the next
// substep's solve starts from (cleared every step).
struct ProjectionSolids {
  std::vector<Vec2> point;
  std::vector<int> body;  // the dynamic body a point belongs to, or -1
  float spacing = 0;      // of the points' lattice: each stands for spacing^2 of area
};
struct ProjectionSystem {
  std::vector<uint32_t> cell;      // fluid cell k -> grid cell
  std::vector<int32_t> neighbour;  // 4 per fluid cell: its fluid index, or -1
  std::vector<float> coefficient;  // 4 per fluid cell
  std::vector<float> diagonal, rhs;
};
struct DensityProjection {
  ProjectionSolids solids;
  ProjectionSystem system;
  std::vector<float> fill, beta, psi;
  std::vector<float> chunk_fill, chunk_beta;  // the splat's partial sums, per chunk of particles
};

// The passes' working arrays, rebuilt every substep, each under the name of
// the pass that writes it; a pass takes the ones it reads or writes as
// arguments. Arrays a pass needs only while it runs it borrows from the arena.
struct PassScratch {
  // The grid stage (sort_by_cell): the cells, the sort's order, its second buffer.
  NeighbourGrid grid;
  std::vector<uint32_t> order;
  std::vector<uint32_t> index_of_id;  // stable id -> current index, kNoIndex if gone
  Particles scratch;
  BodyBoundary body_boundary;
  RelaxationScratch relaxation;
  DensityProjection projection;
  VelocityChanges viscosity;
  PositionCorrections corrections;
  PaddedParticles padded;
  ScratchArena arena;
};

struct WorldState : WorldDefinition, DynamicState, RunContext, DerivedConstants, PassScratch {
  size_t n() const { return p.size(); }
  size_t nmat() const { return materials.size(); }
  float pair_cohesion(int a, int b) const { return cohesion[a * nmat() + b]; }
  ThreadPool& threads_pool() { return *pool; }
  // Storage the particle arrays outgrew while World::keep_replaced_buffers is on.
  ReplacedBuffers replaced_buffers;
};

// What the passes over neighbours read: the particles in the order the grid
// stage sorted them, that grid, the settings and the derived constants, and
// the threads. What a pass writes are its other arguments.
struct NeighbourPassInputs {
  const Particles& p;
  const NeighbourGrid& grid;
  const WorldSettings& settings;
  const DerivedConstants& derived;
  ThreadPool& pool;
  size_t n() const { return p.size(); }
  size_t nmat() const { return derived.mc.size(); }
};
inline NeighbourPassInputs neighbour_pass_inputs(WorldState& s) {
  return {s.p, s.grid, s.settings, s, s.threads_pool()};
}

// Sum of (1 - r/h) over the rest lattice (for bounds on pair sums).
float lattice_sum_linear(const WorldSettings& set);
// Recomputes MaterialConstants, pair tables and obstacle shapes from the definition.
void rebuild_derived(WorldState& s);
// Gives particles added since the last substep (no springs yet) their empty rows.
void extend_spring_rows(DynamicState& state, bool any_springs);
// Removes the particles whose keep[i] == 0, with their spring rows; springs that
// point at them are dropped by the next adjustment, which finds no index for them.
void remove_particles(DynamicState& state, const std::vector<uint8_t>& keep);
// Removes the particles inside body k (grown by the collision radius): a body
// placed in a fluid displaces it. Returns how many.
size_t remove_particles_inside_body(WorldState& s, size_t k);
// Rebuilds index_of_id from the current particle order.
void rebuild_id_index(WorldState& s);

// Deterministic random numbers (splitmix64), state kept in the world and saved.
inline uint64_t next_random(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
inline float random_unit(uint64_t& state) {  // [0, 1)
  return static_cast<float>(next_random(state) >> 40) * (1.0f / 16777216.0f);
}

// The paper's wet friction mu is the fraction of tangential velocity a contact
// removes per frame of 1/30 s (its time unit, section 7.3). Applied every
// substep it must be converted, or more substeps would mean more friction.
inline float friction_per_substep(float mu, float dt) {
  constexpr float kFrictionTimeUnit = 1.0f / 30.0f;
  if (mu <= 0) return 0;
  if (mu >= 1) return 1;
  return 1.0f - std::pow(1.0f - mu, dt / kFrictionTimeUnit);
}

// Two particles nearer than this fraction of h are coincident: their pair
// direction is undefined and coincident_direction gives one.
constexpr float kCoincidentFraction = 1e-6f;
// The coordinate of a padded lane past the end of a candidate range
// (padded_copies): never within h of a particle.
constexpr float kPaddingPosition = 1e30f;

// A fixed direction for a pair of coincident particles, antisymmetric in the
// pair, so that a pass can still push them apart deterministically.
inline Vec2 coincident_direction(uint32_t id_i, uint32_t id_j) {
  uint64_t seed = (static_cast<uint64_t>(std::min(id_i, id_j)) << 32) | std::max(id_i, id_j);
  const float angle = random_unit(seed) * 6.2831853f;
  const Vec2 d{portable_cos(angle), portable_sin(angle)};
  return id_i < id_j ? d : -d;
}

// Calls fn(begin, end) for the contiguous index ranges of the particles in the
// 3x3 cells around particle i (candidates: the caller tests the distance). Inner
// loops over a range are branch-free in the passes, so that they stream.
template <class Fn>
inline void for_each_candidate_range(const NeighbourGrid& grid, size_t i, Fn&& fn) {
  grid.for_each_neighbour_range(grid.particle_cell(i), fn);
}

// Ids are never reused, so the id index and the spring rows, both indexed by
// id, grow with every particle ever made, and a long session with a source
// would run out of 32-bit ids. Once the ids issued pass twice the particles
// alive plus kIdSlack, compact_ids renumbers the live ones 0, 1, ... in their
// order (World::step, before its substeps), and the springs follow. Ids are
// therefore stable between compactions, which only worlds whose particles
// are removed (drains, lifetimes, the sandbox's eraser) ever reach.
constexpr uint64_t kIdSlack = 65536;
bool ids_due_for_compaction(const WorldState& s);
void compact_ids(WorldState& s);

// Each material's particle mass, by material index.
std::vector<float> material_masses(const std::vector<MaterialConstants>& mc);  // padded_masses.cpp

// Which materials are in use, by particles or by sources (a source's material
// counts before it emits): the one place this is worked out.
std::vector<bool> materials_present(const WorldState& s);
// The same as ascending material indices.
std::vector<int> material_indices_in_use(const WorldState& s);

// The stages, one file each (src/sim/<stage>.cpp), as the stage table calls
// them (substep.cpp). The pair kernels among them (pair_kernels.hpp) call the
// copy built for this CPU.

// Sources emit; drains, lifetimes and the cap remove; the cap's message goes
// to messages once (sources_and_drains.cpp).
void emit_and_remove(const WorldDefinition& definition, bool any_springs, DynamicState& state,
                     std::vector<std::string>& messages, float dt);
// The grid stage: spring rows for new particles, the particles sorted by cell
// into the grid (Particles::permute, NeighbourGrid::sort), the id index
// rebuilt (world.cpp).
void sort_by_cell(WorldState& s);
// v += dt g, and the user's push or pull (forces.cpp).
void apply_forces(Particles& p, Vec2 gravity, const UserForce& force, ThreadPool& pool, float dt);

// Viscosity impulses (Alg. 5) as velocity changes, not applied (viscosity.cpp);
// and the plain scalar version the tests compare them with.
void viscosity_impulses(const NeighbourPassInputs& in, PaddedParticles& padded, ScratchArena& arena,
                        VelocityChanges& out, float dt);
void viscosity_impulses_reference(const NeighbourPassInputs& in, VelocityChanges& out, float dt);
// Whether some particle's viscous damping may reach 1, for the fastest speed
// and the materials present (viscosity_bound.cpp).
bool viscosity_may_overshoot(const NeighbourPassInputs& in, float dt, float max_speed_squared,
                             const std::vector<char>& present);
// v += dv (forces.cpp).
void apply_velocity_changes(Particles& p, const VelocityChanges& dv, ThreadPool& pool);

// x_prev = x, x += dt v, and the corrections cleared (forces.cpp).
void predict_positions(Particles& p, PositionCorrections& corrections, ThreadPool& pool, float dt);

// Alg. 4 then Alg. 3, in one pass (springs.cpp): the springs adjusted, made
// and torn, and their displacements in out.disp, not applied; and the plain
// scalar version the tests compare it with.
void relax_springs(const NeighbourPassInputs& in, const std::vector<uint32_t>& index_of_id,
                   Springs& springs, PaddedParticles& padded, ScratchArena& arena,
                   PositionCorrections& out, float dt);
void relax_springs_reference(const NeighbourPassInputs& in,
                             const std::vector<uint32_t>& index_of_id, Springs& springs,
                             PositionCorrections& out, float dt);  // springs_reference.cpp
// The spring pass has seen the newborn particles: they are newborn no more.
void clear_newborn(Particles& p, ThreadPool& pool);  // forces.cpp

// The displacements of one relaxation pass (Alg. 2) in out.disp, with the
// body boundary's pushes in boundary.push, not applied (density_relaxation.cpp);
// and the plain scalar version the tests compare them with. iteration: which
// pass of the substep's relaxation (RelaxationPolicy).
void relaxation_displacements(const NeighbourPassInputs& in, BodyBoundary& boundary,
                              RelaxationScratch& scratch, PaddedParticles& padded,
                              ScratchArena& arena, PositionCorrections& out, float dt,
                              int iteration = 0);
void relaxation_displacements_reference(const NeighbourPassInputs& in, BodyBoundary& boundary,
                                        RelaxationScratch& scratch, PositionCorrections& out,
                                        float dt);  // density_relaxation_reference.cpp
// padded.mass = each particle's mass, padded for eight-wide loads; true when
// every particle is of one material (the pair loops then skip the per-pair
// lookups, and padded.mass is not filled) (padded_masses.cpp).
bool fill_padded_masses(const Particles& p, const std::vector<MaterialConstants>& mc,
                        ThreadPool& pool, PaddedParticles& padded);

// The kernel sums of the lattice continued into a body (body_boundary.cpp).
void build_boundary_table(const WorldSettings& set, BoundaryTable& t);
// Finds each particle's nearest body within h - s/2 (out.body and the rest)
// and sizes out.push; false, with the arrays empty, without bodies (engine
// null) (body_boundary.cpp).
bool find_body_boundaries(const NeighbourPassInputs& in, const BodyEngine* engine,
                          BodyBoundary& out);
// The reaction to the boundary pushes of the last relaxation pass, as impulses
// on the dynamic bodies (body_boundary.cpp).
void apply_boundary_reactions(const Particles& p, const DerivedConstants& derived,
                              const BodyBoundary& boundary, const std::vector<BodyState>& bodies,
                              BodyEngine& engine, float dt);
// Adds to (rho, rho_near) the kernel sums of the body boundary for particle i
// (body_boundary.cpp).
void add_body_boundary_density(const NeighbourPassInputs& in, const BodyBoundary& boundary,
                               size_t i, float* rho, float* rho_near);
// Adds to (rho, rho_near) the kernel sums of the body boundary and the wall
// images for particle i, the images by the scalar loops: the scalar
// reference's (body_boundary.cpp; the passes take the images eight at a time,
// wall_images.cpp).
void add_boundary_density(const NeighbourPassInputs& in, const BodyBoundary& boundary, size_t i,
                          const float* x, const float* y, float* rho, float* rho_near);
// A relaxation pass's pressures as its pair terms read them: P and P_near, and
// with pressure masses where materials mix the same times each particle's
// pressure mass (relaxation_pressure_mass; otherwise null).
struct PassPressureArrays {
  const float* pressure;
  const float* pressure_near;
  const float* force = nullptr;
  const float* force_near = nullptr;
  // The cohesion's fixed repulsion (cohesion_repulsion), for this pass;
  // null where no pair of materials falls short of full cohesion.
  const RestPairPressures* rest = nullptr;
  // Each particle's normalisation scale (RelaxationScratch::strength), which
  // a ghost's pressures take from their particle; null: 1.
  const float* strength = nullptr;
};
// Adds to (dx, dy) the push of the body boundary on particle i, with the
// pass's pressures, and keeps it in boundary.push_x/y[i] (body_boundary.cpp).
void add_body_boundary_displacement(const NeighbourPassInputs& in, BodyBoundary& boundary, size_t i,
                                    const PassPressureArrays& pressures, float dt2, float* dx,
                                    float* dy);
// Adds to (dx, dy) the push of the body boundary and then of the wall images
// on particle i, with the pass's pressures; fills boundary.push_x/y[i] near a
// body. The scalar reference's, as add_boundary_density (body_boundary.cpp).
void add_boundary_displacement(const NeighbourPassInputs& in, BodyBoundary& boundary, size_t i,
                               const float* x, const float* y, const PassPressureArrays& pressures,
                               float dt2, float* dx, float* dy);
// The body boundary as ghost particles (BodyBoundaryModel::kGhosts,
// body_ghosts.cpp): a body's ghost lattice; the ghosts of every body placed,
// sorted by the fluid's cells and given their densities; a particle's kernel
// sums over its ghosts; its push from them with the pass's pressures; the
// impulses its pairs give each ghost; and those impulses applied to the bodies.
BodyGhostLattice build_body_ghosts(const BodyDef& def, const WorldSettings& set);
// The lattice where the settings use ghosts, else none.
BodyGhostLattice body_ghosts_if_used(const BodyDef& def, const WorldSettings& set);
// At least as many as the ghosts and lattice rows the body's lattice takes
// to build, before it is built (0 without ghosts): for the memory budget.
double ghost_count_bound(const BodyDef& def, const WorldSettings& set);
void find_body_ghosts(const NeighbourPassInputs& in, const BodyEngine& engine,
                      GhostParticles& ghosts);
void add_ghost_density(const NeighbourPassInputs& in, const GhostParticles& ghosts, size_t i,
                       float* rho, float* rho_near);
Vec2 ghost_displacement(const NeighbourPassInputs& in, const GhostParticles& ghosts, size_t i,
                        const PassPressureArrays& pressures, float dt2);
void ghost_reactions(const NeighbourPassInputs& in, GhostParticles& ghosts,
                     const PassPressureArrays& pressures, float dt2, float dt);
void apply_ghost_reactions(const GhostParticles& ghosts, const std::vector<BodyState>& bodies,
                           BodyEngine& engine);

// The domain walls as mirrors (WorldSettings::mirror_walls): the kernel sums
// of the images of a particle's neighbours added to its density and
// near-density, and their push (wall_boundary.cpp).
bool near_a_wall(const WorldSettings& set, float x, float y);
void add_wall_images(const NeighbourPassInputs& in, size_t i, const float* x, const float* y,
                     float* rho, float* rho_near);
Vec2 wall_image_push(const NeighbourPassInputs& in, size_t i, const float* x, const float* y,
                     const PassPressureArrays& pressures, float dt2);

// The bodies: Box2D's step, then each particle's collision with them, its
// correction summed into corrections.corr and its reaction given to the body
// (body_coupling.cpp). p is the particles in.p reads, corrected in place:
// each particle's correction depends only on its own position.
void couple_bodies(Particles& p, PositionCorrections& corrections, const NeighbourPassInputs& in,
                   const std::vector<BodyState>& bodies, const BodyGrab& grab, BodyEngine& engine,
                   float dt);
// Walls and static obstacles (collisions.cpp): positions corrected in place,
// the corrections summed into corrections.corr.
void resolve_collisions(Particles& p, PositionCorrections& corrections,
                        const WorldSettings& settings, const DerivedConstants& derived,
                        ThreadPool& pool, float dt);
// x += disp and corr += disp: the position corrections of springs, relaxation
// and collisions are summed apart from the positions, so that the velocity
// update v = (x - x_prev) / dt can be done as v = v_predicted + corr / dt. The
// two are equal in exact arithmetic; the second does not turn the rounding of
// positions to float into velocity noise, and keeps pair passes' exact
// antisymmetry, so momentum is conserved to the precision of the sums.
void apply_displacements(Particles& p, PositionCorrections& corrections,
                         ThreadPool& pool);  // forces.cpp
// v = (x - x_prev) / dt; returns false and fills the failure on NaN or a
// speed above blowup_speed (forces.cpp).
bool update_velocities(Particles& p, const PositionCorrections& corrections, float blowup_speed,
                       ThreadPool& pool, Failure* failure, float dt);

// The coarse density projection (RelaxationPolicy::projection_cell > 0):
// particles and bodies moved by the gradient of a potential that removes the
// compression of a grid's cells (density_projection.cpp).
void project_density(WorldState& s, float dt);

}  // namespace ooze::detail
