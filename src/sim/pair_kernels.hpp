// The pair kernels (the vectorised neighbour passes) built once for each
// instruction set and chosen when the library starts (docs/ARCHITECTURE.md,
// "Instruction sets"). The library itself is built for plain x86-64, so that it
// runs on any such machine; collisions.cpp, density_relaxation.cpp, springs.cpp
// and viscosity.cpp are compiled again for x86-64-v3 (AVX2) and x86-64-v4
// (AVX-512), each copy in its own namespace OOZE_ISA, and the fastest copy the
// CPU runs is used. The vector code is the same in every copy and the build
// fuses no multiply-adds (-ffp-contract=off), so all copies give the same bits
// (Determinism.EveryInstructionSetGivesTheGoldenHash).
#pragma once

#include <vector>

namespace ooze::detail {

struct WorldState;

// The namespace of this translation unit's copy of the kernels: set by the
// build for each extra instruction set, isa_base otherwise.
#ifndef OOZE_ISA
#define OOZE_ISA isa_base
#endif

struct PairKernels {
  const char* instruction_set;
  void (*relax_density)(WorldState& s, float dt);
  void (*relaxation_displacements)(WorldState& s, float dt, int iteration);
  void (*apply_viscosity)(WorldState& s, float dt);
  void (*viscosity_impulses)(WorldState& s, float dt);
  void (*relax_springs)(WorldState& s, float dt);
  void (*resolve_collisions)(WorldState& s, float dt);
};

namespace OOZE_ISA {
void relax_density(WorldState& s, float dt);
void relaxation_displacements(WorldState& s, float dt, int iteration);
void apply_viscosity(WorldState& s, float dt);
void viscosity_impulses(WorldState& s, float dt);
void relax_springs(WorldState& s, float dt);
void resolve_collisions(WorldState& s, float dt);
}  // namespace OOZE_ISA

// The kernels in use, and every copy this CPU can run, slowest first.
const PairKernels& pair_kernels();
std::vector<const PairKernels*> runnable_pair_kernels();

}  // namespace ooze::detail
