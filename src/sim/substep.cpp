// The stage table of a substep (substep.hpp). The order is Algorithm 1's
// with one change: particles are sorted by cell once, at the start of the
// substep, and that grid serves every pair pass (world.cpp says why).
#include "substep.hpp"

#include <chrono>

#include "invariants.hpp"

namespace ooze::detail {

namespace {

bool always(const WorldState&) {
  return true;
}

bool viscosity_needed(const WorldState& s) {
  return s.any_viscosity;
}

// The spring passes walk every particle: only when a particle can have springs
// (the material table holds spring materials even when no particle uses one).
bool springs_needed(const WorldState& s) {
  if (!s.any_springs) return false;
  if (s.springs.stored() > 0) return true;
  for (const uint16_t m : s.p.material)
    if (s.mc[m].springs != SpringMode::kNone) return true;
  return false;
}

bool bodies_present(const WorldState& s) {
  return !s.bodies.empty();
}

// Double density relaxation: each iteration's displacements, then the body
// boundary's reaction on the bodies (RelaxationPolicy, MODEL.md section 9).
void relax_density(WorldState& s, float dt) {
  const NeighbourPassInputs in = neighbour_pass_inputs(s);
  BodyEngine* engine = s.bodies.empty() ? nullptr : s.engine.get();
  for (int iteration = 0; iteration < s.settings.relaxation.iterations; ++iteration) {
    find_body_boundaries(in, engine, s.body_boundary);
    relaxation_displacements(in, s.body_boundary, s.relaxation, s.padded, s.arena, s.corrections,
                             dt, iteration);
    apply_displacements(s.p, s.corrections, s.threads_pool());
    if (engine) apply_boundary_reactions(s.p, s, s.body_boundary, s.bodies, *engine, dt);
  }
}

const SubstepStage kStages[] = {
    // Sources emit; drains, lifetimes and the cap remove.
    {"emit", always,
     [](const SubstepContext& c) {
       emit_and_remove(c.s, c.s.any_springs, c.s, c.s.messages, c.dt);
       return true;
     }},
    // Counting sort by cell: the neighbour search of section 7.1.
    {"grid", always,
     [](const SubstepContext& c) {
       sort_by_cell(c.s);
       if (kCheckInvariants) validate_sort(c.s);
       return true;
     }},
    // v += dt g (Alg. 1 line 3) and the user's push or pull.
    {"forces", always,
     [](const SubstepContext& c) {
       apply_forces(c.s.p, c.s.settings.gravity, c.s.user_force, c.s.threads_pool(), c.dt);
       return true;
     }},
    // Viscosity impulses (Alg. 5).
    {"viscosity", viscosity_needed,
     [](const SubstepContext& c) {
       viscosity_impulses(neighbour_pass_inputs(c.s), c.s.padded, c.s.arena, c.s.viscosity, c.dt);
       apply_velocity_changes(c.s.p, c.s.viscosity, c.s.threads_pool());
       return true;
     }},
    // x_prev = x; x += dt v (Alg. 1 lines 8-10).
    {"predict", always,
     [](const SubstepContext& c) {
       predict_positions(c.s.p, c.s.corrections, c.s.threads_pool(), c.dt);
       return true;
     }},
    // Spring adjustment and plasticity (Alg. 4), then displacements (Alg. 3).
    {"springs", springs_needed,
     [](const SubstepContext& c) {
       relax_springs(neighbour_pass_inputs(c.s), c.s.index_of_id, c.s.springs, c.s.padded,
                     c.s.arena, c.s.corrections, c.dt);
       clear_newborn(c.s.p, c.s.threads_pool());
       apply_displacements(c.s.p, c.s.corrections, c.s.threads_pool());
       return true;
     }},
    // Double density relaxation (Alg. 2).
    {"relaxation", always,
     [](const SubstepContext& c) {
       relax_density(c.s, c.dt);
       return true;
     }},
    // Rigid bodies (Alg. 6).
    {"bodies", bodies_present,
     [](const SubstepContext& c) {
       couple_bodies(c.s.p, c.s.corrections, neighbour_pass_inputs(c.s), c.s.bodies, c.s.body_grab,
                     *c.s.engine, c.dt);
       return true;
     }},
    // The coarse density projection (MODEL.md section 9, item 12).
    {"projection", [](const WorldState& s) { return s.settings.relaxation.projection_cell > 0; },
     [](const SubstepContext& c) {
       project_density(c.s, c.dt);
       return true;
     }},
    // Walls and static obstacles, friction, stickiness (section 6).
    {"collisions", always,
     [](const SubstepContext& c) {
       resolve_collisions(c.s.p, c.s.corrections, c.s.settings, c.s, c.s.threads_pool(), c.dt);
       return true;
     }},
    // v = (x - x_prev) / dt (Alg. 1 line 20) and the health scan.
    {"velocity", always,
     [](const SubstepContext& c) {
       return update_velocities(c.s.p, c.s.corrections, c.s.settings.blowup_speed,
                                c.s.threads_pool(), &c.s.failure, c.dt);
     }},
};

constexpr size_t kStageCount = sizeof(kStages) / sizeof(kStages[0]);

}  // namespace

const SubstepStage* substep_stages() {
  return kStages;
}
size_t substep_stage_count() {
  return kStageCount;
}

bool run_substep(WorldState& s, float dt) {
  s.stage_ms.resize(kStageCount, 0.0);
  const SubstepContext context{s, dt};
  ++s.timed_substeps;
  for (size_t k = 0; k < kStageCount; ++k) {
    const SubstepStage& stage = kStages[k];
    if (!stage.enabled(s)) continue;
    const auto start = std::chrono::steady_clock::now();
    const bool ok = stage.run(context);
    s.stage_ms[k] +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!ok) return false;
  }
  if (kCheckInvariants) validate_world(s);
  return true;
}

}  // namespace ooze::detail
