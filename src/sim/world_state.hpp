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
};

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
  // Attraction factor of a pair: cohesion(a, b) * min(tension_a, tension_b).
  std::vector<float> pair_attraction;
  std::vector<ObstacleShape> shapes;
  std::vector<BodyShape> body_shapes;  // each body grown by the collision radius
  BoundaryTable boundary_table;
  float rest_density = 1, rest_near_density = 1;
  int rest_neighbours = 0;
  float collision_radius = 0;
  bool any_springs = false, any_viscosity = false;
};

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

// The passes' own working arrays, rebuilt every substep.
struct PassScratch {
  // The grid stage (sort_by_cell): cells, the sort's order and its second buffer.
  NeighbourGrid grid;
  std::vector<uint32_t> order;
  std::vector<uint32_t> index_of_id;  // stable id -> current index, kNoIndex if gone
  Particles scratch;
  // The body boundary (find_body_boundaries): per particle, the nearest body
  // within h - s/2 (-1: none), the distance to its surface, the outward normal
  // there, and the boundary displacement given.
  std::vector<int> boundary_body;
  std::vector<float> boundary_distance, boundary_nx, boundary_ny, boundary_push_x, boundary_push_y;
  // The relaxation: densities, then pressures, and the pressures its
  // iterations have applied so far in this substep.
  std::vector<float> pressure, pressure_near;
  std::vector<float> applied_pressure, applied_pressure_near;
  // Viscosity: the velocity changes and each particle's damping.
  std::vector<float> dvx, dvy, damping;
  // The spring displacements' sums (springs.cpp), 3n each: the terms from the
  // row of cells above a particle, its own row and the row below.
  std::vector<float> spring_acc_x, spring_acc_y;
  PositionCorrections corrections;
  // Copies with simd::kLanes of padding, for the vectorised neighbour loops.
  std::vector<float> pad_x, pad_y, pad_vx, pad_vy, pad_mass;
  // Sources and drains: which particles stay.
  std::vector<uint8_t> keep;
  ScratchArena arena;
};

struct WorldState : WorldDefinition, DynamicState, RunContext, DerivedConstants, PassScratch {
  size_t n() const { return p.size(); }
  size_t nmat() const { return materials.size(); }
  float pair_cohesion(int a, int b) const { return cohesion[a * nmat() + b]; }
  ThreadPool& threads_pool() { return *pool; }
};

// Sum of (1 - r/h) over the rest lattice (for bounds on pair sums).
float lattice_sum_linear(const WorldState& s);
// Recomputes MaterialConstants, pair tables and obstacle shapes from the definition.
void rebuild_derived(WorldState& s);
// Gives particles added since the last substep (no springs yet) their empty rows.
void extend_spring_rows(WorldState& s);
// Removes the particles whose keep[i] == 0, with their spring rows; springs that
// point at them are dropped by the next adjustment, which finds no index for them.
void remove_particles(WorldState& s, const std::vector<uint8_t>& keep);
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
  const Vec2 d{std::cos(angle), std::sin(angle)};
  return id_i < id_j ? d : -d;
}

// Calls fn(begin, end) for the contiguous index ranges of the particles in the
// 3x3 cells around particle i (candidates: the caller tests the distance). Inner
// loops over a range are branch-free in the passes, so that they stream.
template <class Fn>
inline void for_each_candidate_range(const WorldState& s, size_t i, Fn&& fn) {
  s.grid.for_each_neighbour_range(s.grid.particle_cell(i), fn);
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
std::vector<float> material_masses(const WorldState& s);  // padded_masses.cpp

// Which materials are in use, by particles or by sources (a source's material
// counts before it emits): the one place this is worked out.
std::vector<bool> materials_present(const WorldState& s);
// The same as ascending material indices.
std::vector<int> material_indices_in_use(const WorldState& s);

// The stages, one file each (src/sim/<stage>.cpp). The pair kernels among them
// (pair_kernels.hpp) call the copy built for this CPU.
void emit_and_remove(WorldState& s, float dt);  // sources_and_drains.cpp
void sort_by_cell(WorldState& s);               // world.cpp
// v += dt g, and the user's push or pull (forces.cpp).
void apply_forces(Particles& p, Vec2 gravity, const UserForce& force, ThreadPool& pool, float dt);
void apply_viscosity(WorldState& s, float dt);  // viscosity.cpp
// Whether some particle's viscous damping may reach 1, for the fastest speed
// and the materials present (viscosity_bound.cpp).
bool viscosity_may_overshoot(const WorldState& s, float dt, float max_speed_squared,
                             const std::vector<char>& present);
// The velocity changes of apply_viscosity (dvx, dvy), not applied; and the plain
// scalar version the tests compare them with.
void viscosity_impulses(WorldState& s, float dt);            // viscosity.cpp
void viscosity_impulses_reference(WorldState& s, float dt);  // viscosity_reference.cpp
// x_prev = x, x += dt v, and the corrections cleared (forces.cpp).
void predict_positions(Particles& p, PositionCorrections& corrections, ThreadPool& pool, float dt);
// Alg. 4 then Alg. 3, in one pass (springs.cpp).
void relax_springs(WorldState& s, float dt);
void relax_springs_reference(WorldState& s, float dt);  // springs_reference.cpp
void relax_density(WorldState& s, float dt);            // density_relaxation.cpp
// The displacements of relax_density (disp_x, disp_y, boundary pushes), not applied;
// and the plain scalar version the tests compare them with.
// iteration: which pass of the substep's relaxation (RelaxationPolicy).
void relaxation_displacements(WorldState& s, float dt,
                              int iteration = 0);  // density_relaxation.cpp
// pad_mass = each particle's mass, padded for eight-wide loads; true when every
// particle is of one material (the pair loops then skip the per-pair lookups).
bool fill_padded_masses(WorldState& s);                            // padded_masses.cpp
void relaxation_displacements_reference(WorldState& s, float dt);  // *_reference.cpp
void build_boundary_table(WorldState& s);                          // body_boundary.cpp
// The domain walls as mirrors (WorldSettings::mirror_walls): the kernel sums
// of the images of a particle's neighbours added to its density and
// near-density, and their push (wall_boundary.cpp).
bool near_a_wall(const WorldSettings& set, float x, float y);
void add_wall_images(const WorldState& s, size_t i, const float* x, const float* y, float* rho,
                     float* rho_near);
Vec2 wall_image_push(const WorldState& s, size_t i, const float* x, const float* y,
                     const float* pressure, const float* pressure_near, float dt2);
// Adds to (rho, rho_near) the kernel sums of the body boundary and the wall
// images for particle i (body_boundary.cpp).
void add_boundary_density(const WorldState& s, size_t i, const float* x, const float* y, float* rho,
                          float* rho_near);
// Adds to (dx, dy) the push of the body boundary and then of the wall images
// on particle i, with the pass's pressures; fills boundary_push_x/y[i] near a
// body (body_boundary.cpp).
void add_boundary_displacement(WorldState& s, size_t i, const float* x, const float* y,
                               const float* pressure, const float* pressure_near, float dt2,
                               float* dx, float* dy);
// Finds each particle's nearest body within h - s/2 (boundary_body and the rest)
// and sizes boundary_push; false, with the arrays empty, in a world without bodies.
bool find_body_boundaries(WorldState& s);                // body_boundary.cpp
void apply_boundary_reactions(WorldState& s, float dt);  // body_boundary.cpp
void couple_bodies(WorldState& s, float dt);             // body_coupling.cpp
void resolve_collisions(WorldState& s, float dt);        // collisions.cpp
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

}  // namespace ooze::detail
