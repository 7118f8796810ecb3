// The simulation world: particles of several materials, springs, sources,
// drains and static obstacles, advanced by the step of Clavet et al. 2005
// (Algorithm 1) extended to fluids of different densities. See docs/MODEL.md.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ooze/world_config.hpp"

namespace ooze {

namespace detail {
struct WorldState;
}

// The wall-clock time spent in one stage of the substep, summed since the
// last reset. The stages and their names: src/sim/substep.cpp.
struct StageTiming {
  std::string name;
  double milliseconds = 0;
};

// A radial push (strength > 0) or pull (< 0) in m/s^2 at the centre, falling
// linearly to zero at the radius, applied with gravity every substep.
struct UserForce {
  bool active = false;
  Vec2 center;
  float radius = 0.2f;
  float strength = 0.0f;
};

// A mouse joint: a damped spring that pulls a point of a body
// towards a target, as Box2D's b2MouseJoint does (the Box2D world is rebuilt
// every step, so the joint is a force applied before each substep).
struct BodyGrab {
  bool active = false;
  size_t body = 0;
  Vec2 local_anchor;         // the grabbed point, in the body's frame, m
  Vec2 target;               // where it is pulled, m
  float stiffness = 120.0f;  // 1/s^2: acceleration per metre of stretch
  float damping = 15.0f;     // 1/s
};

// A rigid body's current state.
struct BodyState {
  BodyDef def;                 // as defined (its pose and velocity fields are the initial ones)
  Vec2 position;               // body origin, m
  float angle = 0;             // radians
  Vec2 linear_velocity;        // of the centre of mass, m/s
  float angular_velocity = 0;  // rad/s
};

// Why a run stopped: a NaN or a particle faster than settings.blowup_speed.
struct Failure {
  int64_t step = 0;  // the step (1-based) in which it was detected
  std::string reason;
  std::vector<uint32_t> particle_ids;  // the first few particles affected
};

// A clear error for a state file that is not ours, from another version, or damaged.
class StateFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class World {
 public:
  // Throws std::invalid_argument when the configuration is inconsistent.
  explicit World(const WorldConfig& config);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  // Advances one time step (settings().time_step) in substeps. Does nothing once failed().
  void step();

  // Time and counters.
  double time() const;
  int64_t step_count() const;
  int last_substeps() const;
  // How much of its pressures the relaxation applied in the last substep: the
  // mean over the particles of the normalisation's scale (docs/MODEL.md
  // section 9). 1 is the paper's pass at full strength; a normalised pass in
  // substeps too long for it is softened, and its cohesion and stiffness with it.
  float relaxation_strength() const;

  // Particles, in the solver's current order (it changes every substep; ids do not).
  size_t particle_count() const;
  const float* x() const;
  const float* y() const;
  const float* vx() const;
  const float* vy() const;
  const uint16_t* material_index() const;
  const uint32_t* id() const;
  // Number of springs (each counted once).
  size_t spring_count() const;
  // Flat list of springs as (id_a, id_b, rest length) with id_a < id_b, in a fixed order.
  struct SpringRecord {
    uint32_t a, b;
    float rest_length;
  };
  std::vector<SpringRecord> springs() const;

  const WorldSettings& settings() const;
  const std::vector<Material>& materials() const;
  // Indices of the materials in use, by particles or by sources, ascending.
  std::vector<int> materials_in_use() const;
  const std::vector<Obstacle>& obstacles() const;
  const std::vector<Source>& sources() const;
  const std::vector<Drain>& drains() const;
  // Rigid bodies (Box2D), in definition order.
  const std::vector<BodyState>& bodies() const;
  // Axis-aligned bounds of a body at its current pose.
  void body_bounds(size_t index, Vec2* min, Vec2* max) const;
  // Adds a body now, removing the particles inside it; returns its index.
  size_t add_body(const BodyDef& body);
  float cohesion(int a, int b) const;
  // Particle mass of a material: density * spacing^2, kg per metre of depth.
  float particle_mass(int material) const;
  // Rest density of the density kernel (the paper's rho0), for the world's h and spacing.
  float rest_kernel_density() const;
  int rest_neighbour_count() const;

  // Edits between steps. Results stay deterministic.
  void set_gravity(Vec2 gravity);
  // Throws std::invalid_argument for a parameter out of its range (material_problem).
  void set_material(int index, const Material& material);
  void set_user_force(const UserForce& force);
  void set_body_grab(const BodyGrab& grab);
  const BodyGrab& body_grab() const;
  // The body whose shape contains the point, or -1.
  int body_at(Vec2 point) const;
  void set_substeps(const SubstepPolicy& policy);
  void set_particle_cap(int64_t cap);
  void set_threads(int threads);  // 0 = all hardware threads
  int threads() const;
  // For readers that hold pointers to the particle arrays across steps (the
  // Python module's NumPy views). The arrays trade buffers every substep, and
  // an array that outgrows its buffer moves to a bigger one; while this is
  // on, such an outgrown buffer is kept, not freed, until
  // release_replaced_buffers(). A held pointer then always reads memory the
  // world owns, though after a step not necessarily the current state.
  void keep_replaced_buffers(bool keep);
  void release_replaced_buffers();

  // Adds particles now (respecting the cap); returns how many were added.
  size_t add_particles(const std::vector<ParticleInit>& particles);
  // Removes particles within radius of center; returns how many.
  size_t remove_particles_in_circle(Vec2 center, float radius);

  // Messages the world wants a user to see (the cap reached, ...), each once.
  std::vector<std::string> take_messages();
  bool failed() const;
  const Failure& failure() const;

  // Every stage of the substep in order, with its time.
  std::vector<StageTiming> stage_timings() const;
  int64_t timed_substeps() const;
  void reset_stage_timings();

  // 64-bit digest of the bits of all positions, velocities, ids and springs.
  uint64_t state_hash() const;

  // Whole-state binary save and load; a reloaded world continues bit-identically.
  // A file of another format version is refused (state_file.cpp gives the layout).
  static constexpr uint32_t kStateFileVersion = 12;
  void save(std::ostream& out) const;
  static World load(std::istream& in);  // throws StateFileError
  void save_file(const std::string& path) const;
  static World load_file(const std::string& path);

  detail::WorldState& state() { return *state_; }
  const detail::WorldState& state() const { return *state_; }

 private:
  World();
  std::unique_ptr<detail::WorldState> state_;
};

}  // namespace ooze
