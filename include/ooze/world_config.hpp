// Plain definition structs from which a World is built. Every default is safe;
// the scene loader fills these from JSON, tests and the sandbox fill them in code.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ooze/material.hpp"
#include "ooze/vec2.hpp"

namespace ooze {

// A static obstacle. Segments are stored as thin boxes of the given thickness.
struct Obstacle {
  enum class Shape { kBox, kCircle, kSegment };
  std::string name;
  Shape shape = Shape::kBox;
  Vec2 center;                    // box and circle
  Vec2 half_extents{0.1f, 0.1f};  // box, m
  float angle = 0.0f;             // box, radians, counter-clockwise
  float radius = 0.1f;            // circle, m
  Vec2 a, b;                      // segment end points
  float thickness = 0.02f;        // segment, m
  // Per-surface overrides of the material's wet friction and stickiness.
  std::optional<float> friction;
  std::optional<float> stickiness;
};

// A rigid body, simulated by Box2D and coupled to the particles both ways
// (Clavet et al. 2005 Alg. 6; docs/MODEL.md section 13). Density is in kg/m^3
// with the world's 1 m depth, so a body's mass is density * area.
struct BodyDef {
  enum class Shape { kBox, kCircle, kPolygon };
  std::string name;
  Shape shape = Shape::kBox;
  Vec2 half_extents{0.1f, 0.1f};  // box, m
  float radius = 0.1f;            // circle, m
  // Polygon: convex, counter-clockwise, 3 to 8 vertices, relative to position
  // (the body origin); the solver recentres nothing.
  std::vector<Vec2> vertices;
  Vec2 position;                  // m
  float angle = 0.0f;             // radians
  Vec2 linear_velocity;           // m/s
  float angular_velocity = 0.0f;  // rad/s
  float density = 500.0f;         // kg/m^3
  float friction = 0.4f;          // body-body and body-wall (Box2D)
  float restitution = 0.1f;       // body-body and body-wall (Box2D)
  bool dynamic = true;            // false: static, never moves
  // Per-body overrides of the particle materials' wet friction and stickiness.
  std::optional<float> particle_friction;
  std::optional<float> stickiness;
};

// Emits particles at a rate, through a nozzle of some width, with random spread.
struct Source {
  std::string name;
  Vec2 position;
  Vec2 direction{0.0f, -1.0f};  // normalised on use
  float speed = 2.0f;           // m/s
  float spread = 0.0f;          // radians, full angle of random jitter
  float width = 0.1f;           // m, nozzle width across the direction
  float rate = 500.0f;          // particles per second
  int material = 0;             // index into WorldConfig::materials
  int64_t limit = 0;            // total particles to emit, 0 = no limit
  float lifetime = 0.0f;        // s, 0 = particles live forever
  float start_time = 0.0f;      // s
  float stop_time = 0.0f;       // s, 0 = never stops
};

// Removes every particle that enters its region.
struct Drain {
  enum class Shape { kBox, kCircle };
  std::string name;
  Shape shape = Shape::kBox;
  Vec2 center;
  Vec2 half_extents{0.1f, 0.1f};
  float radius = 0.1f;
};

// Bounds that keep a world within this machine's reach, and the solver's
// integers in range. The domain in interaction radii squared, (width / h)
// (height / h): the neighbour grid has two cells per h across and one up, so
// at most 2^25 cells (a 3 x 2 m tank at h = 0.06 is 1,667).
constexpr double kMaxDomainArea = 16777216.0;
// Particles (about 200 bytes each for water, 340 for slime: 5 to 9 GB).
constexpr int64_t kMaxParticles = 25000000;
// Materials: every pair of them has a cohesion and viscosity entry.
constexpr int kMaxMaterials = 1024;

// The smallest side of a body (a box's side, a circle's diameter, the distance
// between two of a polygon's vertices), m: Box2D's linear slop. Box2D welds
// polygon corners closer than half of it, and a box thinner than that leaves
// it a degenerate polygon, on which it aborts.
constexpr double kMinBodySide = 0.005;

// What is wrong with a body's definition, or "" if nothing: its density,
// friction and restitution, and its shape (kMinBodySide, a convex
// counter-clockwise polygon of 3 to 8 vertices). The World refuses such a
// body; the sandbox asks first.
std::string body_problem(const BodyDef& body);

// What is wrong with a source in a domain [0, width] x [0, height], or "" if
// nothing: its numbers (finite, a direction that is not zero, width and rate
// > 0), and its nozzle, the segment of its width across the direction centred
// on its position, which must lie inside the domain: a particle emitted past
// a wall would start outside the world.
std::string source_problem(const Source& source, float width, float height);

// The most substeps a step may take: far past any need (the paper's pass takes
// 64 at 75,000 particles), and short of a count that would never finish.
constexpr int kMaxSubsteps = 10000;

// How a world step is split into substeps.
struct SubstepPolicy {
  int fixed = 0;  // > 0: always this many substeps per step
  int min = 1;    // adaptive: bounds on the count
  int max = 64;
  float cfl = 0.4f;  // adaptive: a particle moves at most cfl * h per substep
};

// How a material's surface tension t weakens the relaxation's attraction
// (docs/MODEL.md section 4, "The attraction as a softened pressure").
enum class AttractionLaw {
  // A pair's net attraction (D_ij < 0) is scaled by t. Not the gradient of an
  // energy: at 60 neighbours or many substeps it gives a fluid at rest energy.
  kPairs,
  // Below the lattice density the pressure rises with slope t k instead of k;
  // every pair's term is whole. The pass is the gradient of an energy at any t.
  kPressure,
};

// How a rigid body's side of a particle's neighbourhood enters the relaxation
// (docs/MODEL.md section 13).
enum class BodyBoundaryModel {
  // The rest lattice continued into the body, as kernel sums tabulated against
  // the distance to the surface, pushed with the particle's own pressures.
  kTable,
  // Ghost particles fixed in the body on the rest lattice, each with a density
  // of its own: every (particle, ghost) pair is a pair of the pass, so the
  // boundary is the gradient of the relaxation's energy. Needs one iteration.
  kGhosts,
};

// How the double density relaxation (Clavet et al. 2005 Alg. 2) is solved in a
// substep (docs/MODEL.md section 9). One iteration, not normalised, is the
// paper's pass in its Jacobi form.
struct RelaxationPolicy {
  int iterations = 1;  // passes of Alg. 2 per substep, each from the positions the last one left
  // Scale each particle's pressure down where a pass of the paper's would
  // overshoot (by 1 / (1 + 4 max(0, dt^2 kappa_i - 0.35)), kappa_i a bound on
  // how fast its own pressure changes its density): a pass then does not
  // overshoot however long the substep. (How far particles move still bounds
  // the substep.)
  bool normalised = true;
  // Adaptive substeps with a normalised relaxation: how many times softer than
  // its stiffness says a fluid at rest may be made, >= 1. At 1 the pass at
  // rest is the paper's.
  float tolerance = 1.0f;
  // With iterations > 1 and normalised: accelerate the iterations by
  // Chebyshev's semi-iterative method (Wang 2015), each particle's spectral
  // radius taken as 1 minus its normalisation's scale: the same backward-Euler
  // relaxation in fewer iterations (MODEL.md section 9, item 9).
  bool chebyshev = false;
  // > 0: after the relaxation, project the density on a grid of cells this
  // many h wide (Kugelstadt et al. 2019): the particles and bodies moved by the
  // gradient of a potential that removes every cell's compression, scaled by
  // their inverse mass, so that the pressure reaches across the whole fluid
  // in one substep (MODEL.md section 9, item 12). 0: off.
  float projection_cell = 0.0f;
  // Where materials of different densities mix: each particle's pressures act
  // with its pressure mass and the pair's term is an impulse over each
  // particle's own mass, so the pressure is continuous across an interface
  // and a light particle feels Archimedes' force (MODEL.md section 4,
  // "Fluids of different densities"). false: each pair's D_ij split in inverse
  // proportion to mass, the relaxation of sessions 1 to 13. One material runs
  // the paper's pass either way.
  bool pressure_masses = true;
  // Between materials: a net attraction is scaled by the pair's surface
  // tension as within one material, and the cohesion's shortfall is a fixed
  // pair repulsion that takes back (1 - cohesion) of that attraction at rest
  // (MODEL.md section 4, "Cohesion between materials"). The pair's pull at
  // rest is the same either way; this way an interface is no livelier than
  // the fluids beside it (at h = 4.4 spacings 0.03 m/s against 0.21). false:
  // the net attraction scaled by cohesion x tension, the law of sessions 1 to
  // 18. One material is the same either way.
  bool cohesion_repulsion = true;
  // How the surface tension weakens the attraction (AttractionLaw above). At
  // t = 1 both laws are the paper's pass.
  AttractionLaw attraction = AttractionLaw::kPairs;
  // How bodies enter the relaxation (BodyBoundaryModel above).
  BodyBoundaryModel body_boundary = BodyBoundaryModel::kTable;
  // With ghosts: the share of the fluid's own pull at rest that a (particle,
  // ghost) pair keeps, in [0, 1]; a fixed pair repulsion takes back the rest,
  // as the cohesion between materials does. It sets the contact angle: at
  // h = 4.4 spacings 1 wets the body and 0 meets a wall at about 90 degrees
  // (docs/MODEL.md section 4, "The attraction as a softened pressure", item 8).
  float body_cohesion = 1.0f;
};

// The narrowest projection cell, in h: narrower cells hold too few particles
// for a lattice's fill to be even (MODEL.md section 9, item 12), and the
// projection's grid stays no finer than the neighbour grid.
constexpr float kMinProjectionCell = 1.0f;

// The largest h over spacing: some 3,200 neighbours a particle. The rest
// densities are lattice sums over (2 h / spacing)^2 points, and a ratio of a
// million would take hours before the first step.
constexpr double kMaxSmoothingRatio = 32;

// The solver's default interaction radius over rest spacing: a scene that sets
// only one of them gets the other at this ratio.
constexpr float kDefaultSmoothingRatio = 3.0f;

struct WorldSettings {
  float width = 3.0f;  // domain [0, width] x [0, height], m
  float height = 2.0f;
  Vec2 gravity{0.0f, -9.81f};                  // m/s^2
  float spacing = 0.02f;                       // rest particle spacing, m
  float h = kDefaultSmoothingRatio * spacing;  // interaction radius, m (24 neighbours)
  float time_step = 1.0f / 60.0f;              // s per step (a frame)
  SubstepPolicy substeps;
  RelaxationPolicy relaxation;
  int64_t particle_cap = 1000000;
  uint64_t seed = 1;
  float wall_friction = -1.0f;    // < 0: use each material's friction
  float wall_stickiness = -1.0f;  // < 0: use each material's stickiness
  // The relaxation sees beyond each wall the mirror images of the fluid, so a
  // particle by a wall has a whole neighbourhood (docs/MODEL.md section 7).
  bool mirror_walls = false;
  float blowup_speed = 100.0f;  // m/s; a faster particle stops the run as a blow-up
};

struct ParticleInit {
  Vec2 position;
  Vec2 velocity;
  int material = 0;
};

// Cohesion between two materials, in [0, 1]: 1 mixes freely, 0 keeps them apart
// (only the attractive part of the pressure is scaled; MODEL.md section 4).
struct Cohesion {
  int a = 0, b = 0;
  float value = 1.0f;
};

struct WorldConfig {
  WorldSettings settings;
  std::vector<Material> materials;
  std::vector<Cohesion> cohesion;
  std::vector<Obstacle> obstacles;
  std::vector<Source> sources;
  std::vector<Drain> drains;
  std::vector<BodyDef> bodies;
  std::vector<ParticleInit> particles;
  int threads = 0;  // 0 = all hardware threads; never changes results
};

// Sum of (1 - q)^a q^b, q = r / h, over the points of a square lattice of the
// given spacing within h, the point at the origin excluded.
float lattice_moment(float h, float spacing, int power_of_one_minus_q, int power_of_q);
// Sum of the Clavet density kernel (1 - r/h)^2 over a square lattice of the given
// spacing, the particle itself excluded: the rest density rho0 of the paper (Alg. 2).
float lattice_density(float h, float spacing);
// The same sum for the near-density kernel (1 - r/h)^3.
float lattice_near_density(float h, float spacing);
// Neighbours within h on that lattice.
int lattice_neighbour_count(float h, float spacing);

}  // namespace ooze
