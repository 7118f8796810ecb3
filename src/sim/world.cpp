// World: construction, the substep loop (Clavet et al. 2005 Algorithm 1,
// extended: docs/ARCHITECTURE.md section 2) and the public accessors.
//
// One deliberate change to the paper's order: particles are sorted by cell
// once, at the start of the substep, and that grid serves every pair pass of
// the substep (viscosity, springs, relaxation). The state between substeps is
// then just positions, velocities, order and springs, so a saved and reloaded
// world continues bit-identically, and only one sort is paid per substep.
// Pairs that come within h during the prediction but were binned more than a
// cell apart are missed for that substep; the kernels vanish at r = h, so the
// missed contributions are small, and the adaptive substep count bounds them.
#include "ooze/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "body_engine.hpp"
#include "body_shape.hpp"
#include "ooze/material_parameters.hpp"
#include "ooze/memory_budget.hpp"
#include "ooze/portable_math.hpp"
#include "substep.hpp"
#include "world_state.hpp"

namespace ooze {

using detail::kNoIndex;
using detail::WorldState;

namespace detail {

// Where the zero of the pressure sits, as the factor kappa in rho0 = rho_lattice
// + kappa (k_near / k) rho_near_lattice (see rebuild_derived). The half-plane
// estimate gives 0.5. Measured as the interior density of a zero-gravity drop
// over the lattice density (h = 3 spacings): 0.996 with kappa 0.38 at surface
// tension 1; at tension 0.15, 0.944 with 0.38, 0.984 with 0.5, 1.017 with 0.6.
// A weaker attraction needs the zero further up; linear in the tension t:
float near_balance(float tension) {
  return 0.38f + 0.2f * (1.0f - tension);
}

namespace {

// Alg. 5's impulse on a pair, dt (1 - q) (sigma u + beta u^2), summed over a
// sheared neighbourhood (u = rate r) gives a stress that grows with
// sum (1 - q) q^2 for sigma and sum (1 - q) q^3 for beta: twice as many
// neighbours, nearly twice as thick. The materials' viscosities were set at
// h = 3 spacings; these factors keep them at any ratio.
struct NeighbourhoodScales {
  float linear_viscosity = 1, quadratic_viscosity = 1;
};

constexpr float kViscosityReferenceRatio = 3.0f;

NeighbourhoodScales neighbourhood_scales(float h, float spacing) {
  const float r = kViscosityReferenceRatio;
  return {lattice_moment(r, 1, 1, 2) / lattice_moment(h, spacing, 1, 2),
          lattice_moment(r, 1, 1, 3) / lattice_moment(h, spacing, 1, 3)};
}

}  // namespace

void rebuild_derived(WorldState& s) {
  const WorldSettings& set = s.settings;
  const float h = set.h;
  s.rest_density = lattice_density(h, set.spacing);
  s.rest_near_density = lattice_near_density(h, set.spacing);
  s.rest_neighbours = lattice_neighbour_count(h, set.spacing);
  s.collision_radius = 0.5f * set.spacing;
  const NeighbourhoodScales ratios = neighbourhood_scales(h, set.spacing);
  // Alg. 3 moves a pair by dt^2 k_spring (1 - q) (L - r): under a strain e a
  // particle feels k_spring sum_j (1 - q_j) r_j^2 e, half from each end.
  const float spring_moment = h * h * lattice_moment(h, set.spacing, 1, 2);
  const size_t nm = s.nmat();
  s.mc.resize(nm);
  s.any_springs = false;
  s.any_viscosity = false;
  for (size_t i = 0; i < nm; ++i) {
    const Material& m = s.materials[i];
    MaterialConstants& c = s.mc[i];
    c.mass = m.density * set.spacing * set.spacing;
    // MODEL.md section 3: k = stiffness / (h rho0), sigma = nu / h^2, beta = b / h.
    c.k = m.stiffness / (h * s.rest_density);
    c.k_near = m.near_stiffness / (h * s.rest_near_density);
    // The near-pressure always pushes, so with the pressure's zero at the lattice
    // density a fluid settles expanded. Where the pressure and near-pressure
    // displacements balance at a free surface (half-plane moments of the kernels:
    // int (1-q) q dq = 1/6, int (1-q)^2 q dq = 1/12, so P = -P_near / 2) the fluid
    // is at rest; putting that balance at the lattice density makes a fluid rest
    // at the spacing its blocks are filled at (MODEL.md section 2). The paper's
    // rho0 is a free parameter (10 in its section 7.3); this is how we choose it.
    // With the tension in the pressure's slope below the lattice density
    // (AttractionLaw::kPressure) the fluid at rest sits above it, on the
    // paper's own slope: the zero is the paper's, at tension 1.
    const bool softened = set.relaxation.attraction == AttractionLaw::kPressure;
    const float tension = std::clamp(m.surface_tension, 0.0f, 1.0f);
    c.rho0 = s.rest_density + near_balance(softened ? 1.0f : tension) *
                                  (c.k > 0 ? c.k_near / c.k : 0.0f) * s.rest_near_density;
    c.rho_soften = softened ? s.rest_density : 0.0f;
    c.tension = softened ? tension : 1.0f;
    c.sigma = m.viscosity_linear / (h * h) * ratios.linear_viscosity;
    c.beta = m.viscosity_quadratic / h * ratios.quadratic_viscosity;
    c.springs = m.springs;
    c.k_spring = 2 * m.spring_stiffness / spring_moment;
    c.yield_stretch = m.yield_stretch;
    c.yield_compress = m.yield_compress;
    c.alpha_stretch = m.plasticity_stretch;
    c.alpha_compress = m.plasticity_compress;
    c.tear_ratio = m.tear_ratio;
    c.friction = m.friction;
    c.stickiness = m.stickiness;
    c.stick_distance = m.stick_distance;
    s.any_springs = s.any_springs || m.springs != SpringMode::kNone;
    s.any_viscosity = s.any_viscosity || c.sigma > 0 || c.beta > 0;
  }
  s.pair_sigma.assign(nm * nm, 0);
  s.pair_beta.assign(nm * nm, 0);
  for (size_t a = 0; a < nm; ++a)
    for (size_t b = 0; b < nm; ++b) {
      s.pair_sigma[a * nm + b] = 0.5f * (s.mc[a].sigma + s.mc[b].sigma);
      s.pair_beta[a * nm + b] = 0.5f * (s.mc[a].beta + s.mc[b].beta);
    }
  if (s.cohesion.size() != nm * nm) s.cohesion.assign(nm * nm, 1.0f);
  s.pair_attraction.assign(nm * nm, 1.0f);
  s.pair_cohesion_shortfall.assign(nm * nm, 0.0f);
  s.any_cohesion_shortfall = false;
  const bool shortfall_as_repulsion = s.settings.relaxation.cohesion_repulsion;
  for (size_t a = 0; a < nm; ++a)
    for (size_t b = 0; b < nm; ++b) {
      const float tension =
          s.settings.relaxation.attraction == AttractionLaw::kPressure
              ? 1.0f
              : std::min(s.materials[a].surface_tension, s.materials[b].surface_tension);
      const float cohesion = s.cohesion[a * nm + b];
      s.pair_attraction[a * nm + b] = shortfall_as_repulsion ? tension : cohesion * tension;
      if (shortfall_as_repulsion && cohesion != 1.0f) {
        s.pair_cohesion_shortfall[a * nm + b] = tension * (1.0f - cohesion);
        s.any_cohesion_shortfall = true;
      }
    }
  s.shapes.clear();
  const float r_c = s.collision_radius;
  for (const Obstacle& o : s.obstacles) {
    ObstacleShape shape;
    shape.friction = o.friction ? *o.friction : -1.0f;
    shape.stickiness = o.stickiness ? *o.stickiness : -1.0f;
    switch (o.shape) {
      case Obstacle::Shape::kCircle:
        shape.is_circle = true;
        shape.center = o.center;
        shape.radius = o.radius + r_c;
        break;
      case Obstacle::Shape::kBox:
        shape.center = o.center;
        shape.axis = {portable_cos(o.angle), portable_sin(o.angle)};
        shape.half = {o.half_extents.x + r_c, o.half_extents.y + r_c};
        break;
      case Obstacle::Shape::kSegment: {
        const Vec2 d = o.b - o.a;
        shape.center = (o.a + o.b) * 0.5f;
        shape.axis = normalized(d);
        if (length(d) == 0) shape.axis = {1, 0};
        shape.half = {0.5f * length(d) + r_c, 0.5f * o.thickness + r_c};
        break;
      }
    }
    s.shapes.push_back(shape);
  }
  s.body_shapes.clear();
  s.body_ghosts.clear();
  for (const BodyState& b : s.bodies) {
    s.body_shapes.emplace_back(b.def, r_c);
    s.body_ghosts.push_back(body_ghosts_if_used(b.def, s.settings));
  }
  build_boundary_table(s.settings, s.boundary_table);
  s.grid.configure(set.width, set.height, h);
}

float lattice_sum_linear(const WorldSettings& set) {
  const float h = set.h, sp = set.spacing;
  const int reach = static_cast<int>(std::ceil(h / sp));
  float sum = 0;
  for (int j = -reach; j <= reach; ++j)
    for (int i = -reach; i <= reach; ++i) {
      const float r = sp * std::sqrt(static_cast<float>(i * i + j * j));
      if ((i || j) && r < h) sum += 1.0f - r / h;
    }
  return sum;
}

void extend_spring_rows(DynamicState& state, bool any_springs) {
  // Per-id rows only where a material has springs (a world of water pays nothing).
  if (any_springs) state.springs.extend(state.next_id);
}

void remove_particles(DynamicState& state, const std::vector<uint8_t>& keep) {
  // A removed particle's own row goes now; springs that other rows hold to it
  // go at the next adjustment, which finds no index for it.
  for (size_t i = 0; i < state.p.size(); ++i)
    if (!keep[i]) state.springs.remove_row(state.p.id[i]);
  state.p.compact(keep);
}

size_t remove_particles_inside_body(WorldState& s, size_t k) {
  const BodyState& b = s.bodies[k];
  const BodyShape& shape = s.body_shapes[k];
  std::vector<uint8_t> keep(s.n(), 1);
  size_t removed = 0;
  for (size_t i = 0; i < s.n(); ++i) {
    Vec2 n;
    const Vec2 local = rotate(Vec2{s.p.x[i], s.p.y[i]} - b.position, -b.angle);
    // The shape is grown by the collision radius r_c. A particle resting on the
    // body sits at r_c from its surface, give or take rounding; only those
    // nearer than r_c / 2 are in its way (a saved scene reloads whole).
    if (shape.distance(local, &n) < -0.5f * s.collision_radius) {
      keep[i] = 0;
      ++removed;
    }
  }
  if (removed > 0) remove_particles(s, keep);
  return removed;
}

std::vector<bool> materials_present(const WorldState& s) {
  std::vector<bool> used(s.nmat(), false);
  for (const uint16_t m : s.p.material)
    used[m] = true;
  for (const Source& src : s.sources)
    used[static_cast<size_t>(src.material)] = true;
  return used;
}

bool ids_due_for_compaction(const WorldState& s) {
  return s.next_id > 2 * static_cast<uint64_t>(s.n()) + kIdSlack;
}

void compact_ids(WorldState& s) {
  // The live ids, renumbered 0, 1, ... in their order: a pair's order, and so
  // every row's owner (its lower id), is kept.
  std::vector<bool> alive(s.next_id, false);
  for (const uint32_t id : s.p.id)
    alive[id] = true;
  std::vector<uint32_t> new_id(s.next_id, kNoIndex);
  uint32_t next = 0;
  for (uint32_t id = 0; id < s.next_id; ++id)
    if (alive[id]) new_id[id] = next++;
  for (uint32_t& id : s.p.id)
    id = new_id[id];
  s.next_id = next;
  rebuild_id_index(s);
  if (s.springs.ids() == 0) return;  // no spring rows: a world without springs
  const Springs::Flat old_rows = s.springs.flatten();
  Springs::Flat rows;
  rows.count.assign(next, 0);
  size_t at = 0;
  for (uint32_t owner = 0; owner < old_rows.count.size() && owner < new_id.size(); ++owner) {
    for (uint32_t k = 0; k < old_rows.count[owner]; ++k, ++at) {
      const uint32_t partner = old_rows.partner[at];
      // A spring to a particle that is gone would be dropped at its next
      // adjustment; it is dropped now.
      if (new_id[owner] == kNoIndex || partner >= new_id.size() || new_id[partner] == kNoIndex)
        continue;
      ++rows.count[new_id[owner]];
      rows.partner.push_back(new_id[partner]);
      rows.rest.push_back(old_rows.rest[at]);
    }
  }
  s.springs.assign(rows);
  extend_spring_rows(s, s.any_springs);
}

std::vector<int> material_indices_in_use(const WorldState& s) {
  const std::vector<bool> used = materials_present(s);
  std::vector<int> out;
  for (size_t m = 0; m < used.size(); ++m)
    if (used[m]) out.push_back(static_cast<int>(m));
  return out;
}

void rebuild_id_index(WorldState& s) {
  s.index_of_id.assign(s.next_id, kNoIndex);
  // Ids are unique, so every particle writes its own slot: chunks are independent.
  uint32_t* index = s.index_of_id.data();
  const uint32_t* id = s.p.id.data();
  auto fill = [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i)
      index[id[i]] = static_cast<uint32_t>(i);
  };
  if (s.pool)
    s.pool->parallel_for(0, s.n(), 16384, fill);
  else
    fill(0, s.n());  // while loading, before the pool exists
}

// The paper's neighbour search (section 7.1), moved to the start of the
// substep (see the top of this file).
void sort_by_cell(WorldState& s) {
  const size_t n = s.n();
  extend_spring_rows(s, s.any_springs);
  s.grid.sort(s.p.x.data(), s.p.y.data(), n, s.order, s.pool.get());
  s.p.permute(s.order, s.scratch, s.pool.get());  // springs are kept by id: nothing to move
  rebuild_id_index(s);
}

namespace {

void validate_body(const BodyDef& b) {
  const std::string problem = body_problem(b);
  if (!problem.empty()) throw std::invalid_argument("body \"" + b.name + "\": " + problem);
}

void validate(const WorldConfig& c) {
  const WorldSettings& s = c.settings;
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  need(s.h > 0 && std::isfinite(s.h), "h must be > 0");
  need(s.spacing > 0 && s.spacing < s.h && s.h / s.spacing <= kMaxSmoothingRatio,
       "spacing must be > 0, < h and at least h / " +
           std::to_string(static_cast<int>(kMaxSmoothingRatio)));
  need(s.width >= 2 * s.h && s.height >= 2 * s.h, "the domain must be at least 2 h wide and high");
  need(std::isfinite(s.width) && std::isfinite(s.height) &&
           static_cast<double>(s.width) / s.h * (static_cast<double>(s.height) / s.h) <=
               kMaxDomainArea,
       "the domain is too large for h: (width / h) (height / h) must be at most " +
           std::to_string(static_cast<int64_t>(kMaxDomainArea)));
  need(s.time_step > 0 && std::isfinite(s.time_step), "time_step must be > 0");
  need(s.substeps.fixed >= 0 && s.substeps.min >= 1 && s.substeps.max >= s.substeps.min,
       "substep bounds must satisfy 1 <= min <= max");
  need(s.substeps.fixed <= kMaxSubsteps && s.substeps.max <= kMaxSubsteps,
       "at most " + std::to_string(kMaxSubsteps) + " substeps per step");
  need(s.substeps.cfl > 0, "cfl must be > 0");
  need(s.relaxation.iterations >= 1 && s.relaxation.iterations <= 64,
       "relaxation iterations must be 1 to 64");
  need(s.relaxation.body_boundary == BodyBoundaryModel::kTable || s.relaxation.iterations == 1,
       "relaxation body_boundary \"ghosts\" needs relaxation iterations 1");
  need(s.relaxation.body_cohesion >= 0 && s.relaxation.body_cohesion <= 1,
       "relaxation body_cohesion must be 0 to 1");
  need(s.relaxation.tolerance >= 1 && std::isfinite(s.relaxation.tolerance),
       "relaxation tolerance must be >= 1");
  need(s.relaxation.projection_cell == 0 || (s.relaxation.projection_cell >= kMinProjectionCell &&
                                             std::isfinite(s.relaxation.projection_cell)),
       "relaxation projection_cell must be 0 (off) or at least 1");
  need(s.particle_cap > 0 && s.particle_cap <= kMaxParticles,
       "particle_cap must be 1 to " + std::to_string(kMaxParticles));
  need(!c.materials.empty() && c.materials.size() <= static_cast<size_t>(kMaxMaterials),
       "need 1 to " + std::to_string(kMaxMaterials) + " materials");
  need(static_cast<int64_t>(c.particles.size()) <= s.particle_cap,
       "more particles than the particle cap");
  for (const Material& m : c.materials) {
    const std::string problem = material_problem(m);
    need(problem.empty(), "material \"" + m.name + "\": " + problem);
  }
  for (const ParticleInit& p : c.particles)
    need(p.material >= 0 && p.material < static_cast<int>(c.materials.size()),
         "particle material out of range");
  for (const Source& src : c.sources) {
    need(src.material >= 0 && src.material < static_cast<int>(c.materials.size()),
         "source material out of range");
    const std::string problem = source_problem(src, s.width, s.height);
    need(problem.empty(), "source \"" + src.name + "\": " + problem);
  }
  for (const BodyDef& b : c.bodies)
    validate_body(b);
  for (const Cohesion& k : c.cohesion)
    need(k.a >= 0 && k.b >= 0 && k.a < static_cast<int>(c.materials.size()) &&
             k.b < static_cast<int>(c.materials.size()),
         "cohesion material out of range");
  const std::string memory = memory_problem(memory_need(c));
  need(memory.empty(), "the world " + memory);
}

}  // namespace
}  // namespace detail

std::string body_problem(const BodyDef& b) {
  if (!(b.density > 0 && std::isfinite(b.density))) return "density must be > 0";
  if (!(b.friction >= 0 && b.restitution >= 0)) return "friction and restitution must be >= 0";
  // In float, as the body's sizes are: a scene's 0.005 m is allowed here too.
  const float side = static_cast<float>(kMinBodySide);
  char min_side[48];
  std::snprintf(min_side, sizeof min_side, "%g m (Box2D's linear slop)", kMinBodySide);
  switch (b.shape) {
    case BodyDef::Shape::kBox:
      if (!(2 * std::min(b.half_extents.x, b.half_extents.y) >= side))
        return std::string("each side of a box must be at least ") + min_side;
      return "";
    case BodyDef::Shape::kCircle:
      if (!(2 * b.radius >= side))
        return std::string("a circle's diameter must be at least ") + min_side;
      return "";
    case BodyDef::Shape::kPolygon: {
      const size_t n = b.vertices.size();
      if (n < 3 || n > 8) return "a polygon needs 3 to 8 vertices";
      for (size_t i = 0; i < n; ++i) {
        const Vec2 e0 = b.vertices[(i + 1) % n] - b.vertices[i];
        const Vec2 e1 = b.vertices[(i + 2) % n] - b.vertices[(i + 1) % n];
        if (!(cross(e0, e1) > 0)) return "a polygon must be convex and counter-clockwise";
        for (size_t j = i + 1; j < n; ++j)
          if (!(length(b.vertices[j] - b.vertices[i]) >= side))
            return std::string("a polygon's vertices must be at least ") + min_side + " apart";
      }
      return "";
    }
  }
  return "unknown shape";
}

std::string source_problem(const Source& src, float width, float height) {
  const bool finite = std::isfinite(src.position.x) && std::isfinite(src.position.y) &&
                      std::isfinite(src.direction.x) && std::isfinite(src.direction.y) &&
                      std::isfinite(src.speed) && std::isfinite(src.spread) &&
                      std::isfinite(src.width) && std::isfinite(src.rate);
  if (!finite) return "its numbers must be finite";
  if (src.direction.x == 0 && src.direction.y == 0) return "its direction must not be zero";
  if (!(src.width > 0 && src.rate > 0 && src.speed >= 0 && src.spread >= 0))
    return "width and rate must be > 0, speed and spread >= 0";
  const Vec2 dir = normalized(src.direction);
  const Vec2 half_across = Vec2{-dir.y, dir.x} * (0.5f * src.width);
  // Within float rounding of the boundary counts as inside, as for blocks.
  const float tolerance = 1e-6f * std::max({1.0f, width, height});
  for (const Vec2 end : {src.position - half_across, src.position + half_across})
    if (!(end.x >= -tolerance && end.y >= -tolerance && end.x <= width + tolerance &&
          end.y <= height + tolerance)) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "the nozzle, %g m wide across the direction, reaches [%g, %g], outside the "
                    "domain [0, %g] x [0, %g]",
                    src.width, end.x, end.y, width, height);
      return text;
    }
  return "";
}

World::World() : state_(std::make_unique<WorldState>()) {}

World::World(const WorldConfig& config) : World() {
  detail::validate(config);
  WorldState& s = *state_;
  s.settings = config.settings;
  s.materials = config.materials;
  s.obstacles = config.obstacles;
  s.sources = config.sources;
  s.source_state.assign(s.sources.size(), {});
  s.drains = config.drains;
  for (const BodyDef& def : config.bodies)
    s.bodies.push_back({def, def.position, def.angle, def.linear_velocity, def.angular_velocity});
  const size_t nm = s.nmat();
  s.cohesion.assign(nm * nm, 1.0f);
  for (const Cohesion& k : config.cohesion) {
    s.cohesion[k.a * nm + k.b] = k.value;
    s.cohesion[k.b * nm + k.a] = k.value;
  }
  s.rng ^= config.settings.seed * 0xD1B54A32D192ED03ull;
  s.p.reserve(config.particles.size());
  for (const ParticleInit& q : config.particles)
    s.p.push_back(q.position.x, q.position.y, q.velocity.x, q.velocity.y,
                  static_cast<uint16_t>(q.material), s.next_id++,
                  std::numeric_limits<float>::infinity());
  s.springs = {};
  detail::rebuild_derived(s);
  detail::extend_spring_rows(s, s.any_springs);
  // A body displaces the fluid it is placed in.
  for (size_t k = 0; k < s.bodies.size(); ++k)
    detail::remove_particles_inside_body(s, k);
  set_threads(config.threads);
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

namespace {

// The longest substep a normalised relaxation is given: where the softening
// of a fluid at rest, relaxation_softening(dt^2 kappa), reaches the policy's
// tolerance (MODEL.md section 9). Infinite for the paper's pass, which the
// wave speed bounds.
float relaxation_substep_bound(const WorldState& s, const std::vector<bool>& used) {
  const RelaxationPolicy& policy = s.settings.relaxation;
  // The paper's pass is bounded by its wave speed instead; with the density
  // projection, the projection holds the density, not the pass's stiffness.
  if (!policy.normalised || policy.projection_cell > 0)
    return std::numeric_limits<float>::infinity();
  float kappa = 0;
  for (size_t m = 0; m < s.nmat(); ++m)
    if (used[m])
      kappa = std::max(kappa, detail::pressure_response(s.mc[m], s.rest_density,
                                                        s.rest_near_density, 1.0f / s.settings.h));
  const float dt2_kappa =
      detail::kPapersPassLimit + (policy.tolerance - 1.0f) / detail::kJacobiCoupling;
  return kappa > 0 ? std::sqrt(dt2_kappa / kappa) : std::numeric_limits<float>::infinity();
}

// Adaptive substeps: a particle moves at most cfl * h per substep, counting the
// elastic wave of springs and, for the paper's relaxation, the pressure wave
// speed (about sqrt(stiffness)); a normalised relaxation is bounded by its
// accuracy instead (relaxation_substep_bound).
int choose_substeps(const WorldState& s) {
  const WorldSettings& set = s.settings;
  if (set.substeps.fixed > 0) return set.substeps.fixed;
  float v2 = 0;
  for (size_t i = 0; i < s.n(); ++i)
    v2 = std::max(v2, s.p.vx[i] * s.p.vx[i] + s.p.vy[i] * s.p.vy[i]);
  float wave = 0;
  const std::vector<bool> used = materials_present(s);
  for (size_t m = 0; m < s.nmat(); ++m) {
    if (!used[m]) continue;
    const Material& mat = s.materials[m];
    if (!set.relaxation.normalised)
      wave = std::max(wave, std::sqrt(mat.stiffness + mat.near_stiffness));
    if (mat.springs != SpringMode::kNone)
      wave = std::max(wave, set.h * std::sqrt(s.mc[m].k_spring * 0.5f * s.rest_neighbours));
  }
  float source_speed = 0;
  for (const Source& src : s.sources)
    source_speed = std::max(source_speed, src.speed);
  for (size_t k = 0; k < s.bodies.size(); ++k)
    source_speed = std::max(source_speed,
                            length(s.bodies[k].linear_velocity) +
                                std::fabs(s.bodies[k].angular_velocity) * s.body_shapes[k].reach());
  const float speed =
      std::sqrt(v2) + length(set.gravity) * set.time_step + wave + source_speed +
      length(s.user_force.active ? Vec2{s.user_force.strength, 0} : Vec2{}) * set.time_step;
  const float dt_max = std::min(set.substeps.cfl * set.h / std::max(speed, 1e-6f),
                                relaxation_substep_bound(s, used));
  // Clamped before the cast: in a blow-up the speed can be huge or NaN, and a
  // float-to-int cast out of range is undefined.
  const float wanted = std::ceil(set.time_step / dt_max);
  if (!(wanted < static_cast<float>(set.substeps.max))) return set.substeps.max;
  return std::max(static_cast<int>(wanted), set.substeps.min);
}

}  // namespace

void World::step() {
  WorldState& s = *state_;
  if (s.failed) return;
  if (detail::ids_due_for_compaction(s)) detail::compact_ids(s);
  const int n = choose_substeps(s);
  const float dt = s.settings.time_step / static_cast<float>(n);
  // Box2D is rebuilt from the body states every step (body_engine.hpp says why).
  if (!s.bodies.empty()) s.engine = std::make_unique<detail::BodyEngine>(s);
  s.projection.psi.clear();  // each step's projection starts cold: nothing to save
  for (int k = 0; k < n; ++k) {
    const bool ok = detail::run_substep(s, dt);
    s.time += dt;
    if (!ok) {
      s.failed = true;
      s.failure.step = s.steps + 1;
      break;
    }
  }
  if (s.engine) {
    s.engine->read_back(s.bodies);
    s.engine.reset();
  }
  s.last_substeps = n;
  ++s.steps;
}

double World::time() const {
  return state_->time;
}
int64_t World::step_count() const {
  return state_->steps;
}
int World::last_substeps() const {
  return state_->last_substeps;
}
float World::relaxation_strength() const {
  const std::vector<float>& strength = state_->relaxation.strength;
  if (strength.empty()) return 1.0f;
  double sum = 0;
  for (const float s : strength)
    sum += s;
  return static_cast<float>(sum / static_cast<double>(strength.size()));
}
size_t World::particle_count() const {
  return state_->n();
}
const float* World::x() const {
  return state_->p.x.data();
}
const float* World::y() const {
  return state_->p.y.data();
}
const float* World::vx() const {
  return state_->p.vx.data();
}
const float* World::vy() const {
  return state_->p.vy.data();
}
const uint16_t* World::material_index() const {
  return state_->p.material.data();
}
const uint32_t* World::id() const {
  return state_->p.id.data();
}
size_t World::spring_count() const {
  return state_->springs.stored();
}

std::vector<World::SpringRecord> World::springs() const {
  const WorldState& s = *state_;
  std::vector<SpringRecord> out;
  out.reserve(s.springs.stored());
  for (size_t i = 0; i < s.n(); ++i) {
    const detail::Springs::Row row = s.springs.row(s.p.id[i]);
    for (uint32_t k = 0; k < row.count; ++k)
      out.push_back({s.p.id[i], row.partner[k], row.rest[k]});
  }
  std::sort(out.begin(), out.end(), [](const SpringRecord& a, const SpringRecord& b) {
    return a.a != b.a ? a.a < b.a : a.b < b.b;
  });
  return out;
}

const WorldSettings& World::settings() const {
  return state_->settings;
}
const std::vector<Material>& World::materials() const {
  return state_->materials;
}
const std::vector<Obstacle>& World::obstacles() const {
  return state_->obstacles;
}
const std::vector<Source>& World::sources() const {
  return state_->sources;
}
const std::vector<Drain>& World::drains() const {
  return state_->drains;
}
const std::vector<BodyState>& World::bodies() const {
  return state_->bodies;
}

void World::body_bounds(size_t index, Vec2* min, Vec2* max) const {
  const BodyState& b = state_->bodies.at(index);
  if (b.def.shape == BodyDef::Shape::kCircle) {
    *min = b.position - Vec2{b.def.radius, b.def.radius};
    *max = b.position + Vec2{b.def.radius, b.def.radius};
    return;
  }
  *min = {1e30f, 1e30f};
  *max = {-1e30f, -1e30f};
  for (const Vec2& v : detail::body_polygon(b.def)) {
    const Vec2 w = b.position + rotate(v, b.angle);
    *min = {std::min(min->x, w.x), std::min(min->y, w.y)};
    *max = {std::max(max->x, w.x), std::max(max->y, w.y)};
  }
}

size_t World::add_body(const BodyDef& body) {
  detail::validate_body(body);
  WorldState& s = *state_;
  if (detail::ghost_count_bound(body, s.settings) > static_cast<double>(kMaxParticles))
    throw std::invalid_argument("body \"" + body.name + "\": its surface needs more than " +
                                std::to_string(kMaxParticles) + " ghost particles");
  s.bodies.push_back(
      {body, body.position, body.angle, body.linear_velocity, body.angular_velocity});
  s.body_shapes.emplace_back(body, s.collision_radius);
  s.body_ghosts.push_back(detail::body_ghosts_if_used(body, s.settings));
  detail::remove_particles_inside_body(s, s.bodies.size() - 1);
  detail::rebuild_id_index(s);
  return s.bodies.size() - 1;
}
float World::cohesion(int a, int b) const {
  return state_->pair_cohesion(a, b);
}
float World::particle_mass(int material) const {
  return state_->mc.at(material).mass;
}
float World::rest_kernel_density() const {
  return state_->rest_density;
}
int World::rest_neighbour_count() const {
  return state_->rest_neighbours;
}

void World::set_gravity(Vec2 gravity) {
  state_->settings.gravity = gravity;
}
void World::set_material(int index, const Material& material) {
  const std::string problem = material_problem(material);
  if (!problem.empty())
    throw std::invalid_argument("material \"" + material.name + "\": " + problem);
  state_->materials.at(index) = material;
  detail::rebuild_derived(*state_);
}
void World::set_user_force(const UserForce& force) {
  state_->user_force = force;
}
void World::set_body_grab(const BodyGrab& grab) {
  state_->body_grab = grab;
}
const BodyGrab& World::body_grab() const {
  return state_->body_grab;
}
int World::body_at(Vec2 point) const {
  for (size_t k = 0; k < state_->bodies.size(); ++k) {
    const BodyState& b = state_->bodies[k];
    const detail::BodyShape shape(b.def, 0.0f);
    Vec2 normal;
    if (shape.distance(rotate(point - b.position, -b.angle), &normal) <= 0)
      return static_cast<int>(k);
  }
  return -1;
}
void World::set_substeps(const SubstepPolicy& policy) {
  state_->settings.substeps = policy;
}
void World::set_particle_cap(int64_t cap) {
  state_->settings.particle_cap = std::max<int64_t>(1, cap);
}
void World::set_threads(int threads) {
  state_->pool = std::make_unique<ThreadPool>(threads);
  state_->threads = state_->pool->size();
}
void World::keep_replaced_buffers(bool keep) {
  detail::ReplacedBuffers* keeper = keep ? &state_->replaced_buffers : nullptr;
  state_->p.replaced = keeper;
  state_->scratch.replaced = keeper;
}
void World::release_replaced_buffers() {
  state_->replaced_buffers.clear();
}
std::vector<int> World::materials_in_use() const {
  return detail::material_indices_in_use(*state_);
}
int World::threads() const {
  return state_->threads;
}

size_t World::add_particles(const std::vector<ParticleInit>& particles) {
  WorldState& s = *state_;
  size_t added = 0;
  for (const ParticleInit& q : particles) {
    if (static_cast<int64_t>(s.n()) >= s.settings.particle_cap) {
      if (!s.cap_reported) {
        s.cap_reported = true;
        s.messages.push_back("particle cap of " + std::to_string(s.settings.particle_cap) +
                             " reached: no more particles are added");
      }
      break;
    }
    if (q.material < 0 || q.material >= static_cast<int>(s.nmat())) continue;
    s.p.push_back(q.position.x, q.position.y, q.velocity.x, q.velocity.y,
                  static_cast<uint16_t>(q.material), s.next_id++,
                  std::numeric_limits<float>::infinity());
    ++added;
  }
  return added;
}

size_t World::remove_particles_in_circle(Vec2 center, float radius) {
  WorldState& s = *state_;
  std::vector<uint8_t> keep(s.n(), 1);
  size_t removed = 0;
  for (size_t i = 0; i < s.n(); ++i) {
    const float dx = s.p.x[i] - center.x, dy = s.p.y[i] - center.y;
    if (dx * dx + dy * dy <= radius * radius) {
      keep[i] = 0;
      ++removed;
    }
  }
  if (removed == 0) return 0;
  detail::remove_particles(s, keep);
  detail::rebuild_id_index(s);
  return removed;
}

std::vector<std::string> World::take_messages() {
  std::vector<std::string> out;
  out.swap(state_->messages);
  return out;
}
bool World::failed() const {
  return state_->failed;
}
const Failure& World::failure() const {
  return state_->failure;
}

std::vector<StageTiming> World::stage_timings() const {
  std::vector<StageTiming> timings;
  const detail::SubstepStage* stages = detail::substep_stages();
  for (size_t k = 0; k < detail::substep_stage_count(); ++k)
    timings.push_back({stages[k].name, k < state_->stage_ms.size() ? state_->stage_ms[k] : 0.0});
  return timings;
}
int64_t World::timed_substeps() const {
  return state_->timed_substeps;
}
void World::reset_stage_timings() {
  state_->stage_ms.assign(detail::substep_stage_count(), 0.0);
  state_->timed_substeps = 0;
}

namespace {
struct Fnv1a {
  uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, size_t size) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) {
      h ^= b[i];
      h *= 1099511628211ull;
    }
  }
  template <class T>
  void array(const std::vector<T>& v) {
    const uint64_t n = v.size();
    bytes(&n, sizeof n);
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
  }
};
}  // namespace

uint64_t World::state_hash() const {
  const WorldState& s = *state_;
  Fnv1a f;
  f.array(s.p.x);
  f.array(s.p.y);
  f.array(s.p.vx);
  f.array(s.p.vy);
  f.array(s.p.id);
  f.array(s.p.material);
  // The springs row by row in id order: what they are, not how they are laid out.
  for (uint32_t a = 0; a < s.springs.ids(); ++a) {
    const detail::Springs::Row row = s.springs.row(a);
    if (row.count == 0) continue;
    f.bytes(&a, sizeof a);
    f.bytes(row.partner, row.count * sizeof *row.partner);
    f.bytes(row.rest, row.count * sizeof *row.rest);
  }
  for (const BodyState& b : s.bodies) {
    f.bytes(&b.position, sizeof b.position);
    f.bytes(&b.angle, sizeof b.angle);
    f.bytes(&b.linear_velocity, sizeof b.linear_velocity);
    f.bytes(&b.angular_velocity, sizeof b.angular_velocity);
  }
  return f.h;
}

void World::save_file(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw StateFileError(path + ": cannot open for writing");
  save(out);
  out.flush();
  if (!out) throw StateFileError(path + ": write failed");
}

World World::load_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw StateFileError(path + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StateFileError(path + ": cannot open");
  try {
    return load(in);
  } catch (const StateFileError& e) {
    throw StateFileError(path + ": " + e.what());
  }
}

}  // namespace ooze
