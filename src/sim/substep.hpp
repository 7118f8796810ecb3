// The substep of Algorithm 1 as a table of stages (docs/ARCHITECTURE.md
// section 2). Each entry names a stage, says when it runs and runs it; the
// substep loop, the stage timings, `ooze bench` and the pass benchmarks all
// read this one table, so adding a stage is adding one entry.
#pragma once

#include <cstddef>

#include "world_state.hpp"

namespace ooze::detail {

// What every stage of one substep is given. The passes take the state and
// dt and work out dt squared and 1 / h themselves, each in one line.
struct SubstepContext {
  WorldState& s;
  float dt;  // the substep, s
};

struct SubstepStage {
  const char* name;                      // as timed and reported by `ooze bench`
  bool (*enabled)(const WorldState& s);  // whether this world needs the stage
  bool (*run)(const SubstepContext& c);  // false: the world failed (s.failure says why)
};

// The stages in the order a substep runs them.
const SubstepStage* substep_stages();
size_t substep_stage_count();

// One substep: every enabled stage in order, each timed into s.stage_ms.
// Returns false on failure.
bool run_substep(WorldState& s, float dt);

}  // namespace ooze::detail
