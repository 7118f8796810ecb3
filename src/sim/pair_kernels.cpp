// Chooses the copy of the pair kernels this CPU runs (pair_kernels.hpp), and
// the library's entry points to them.
#include "pair_kernels.hpp"

#include <atomic>
#include <cstring>

#include "ooze/instruction_set.hpp"
#include "world_state.hpp"

extern "C" {
extern const ooze::detail::PairKernels ooze_pair_kernels_isa_base;
#if defined(OOZE_DISPATCH)
extern const ooze::detail::PairKernels ooze_pair_kernels_isa_avx2;
extern const ooze::detail::PairKernels ooze_pair_kernels_isa_avx512;
#endif
}

namespace ooze::detail {

namespace {

// The features each copy is compiled for (CMakeLists.txt, OOZE_DISPATCH),
// checked one by one: clang has no names for the x86-64 levels.
bool cpu_runs(const PairKernels& kernels) {
#if defined(OOZE_DISPATCH)
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                    __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  if (&kernels == &ooze_pair_kernels_isa_avx2) return avx2;
  if (&kernels == &ooze_pair_kernels_isa_avx512)
    return avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl");
#endif
  return &kernels == &ooze_pair_kernels_isa_base;
}

std::vector<const PairKernels*> built_pair_kernels() {
  return {
    &ooze_pair_kernels_isa_base,
#if defined(OOZE_DISPATCH)
        &ooze_pair_kernels_isa_avx2, &ooze_pair_kernels_isa_avx512
#endif
  };
}

std::atomic<const PairKernels*>& active_kernels() {
  static std::atomic<const PairKernels*> active{runnable_pair_kernels().back()};
  return active;
}

}  // namespace

std::vector<const PairKernels*> runnable_pair_kernels() {
  std::vector<const PairKernels*> runnable;
  for (const PairKernels* kernels : built_pair_kernels())
    if (cpu_runs(*kernels)) runnable.push_back(kernels);
  return runnable;
}

const PairKernels& pair_kernels() {
  return *active_kernels().load(std::memory_order_relaxed);
}

void relaxation_displacements(const NeighbourPassInputs& in, BodyBoundary& boundary,
                              RelaxationScratch& scratch, PaddedParticles& padded,
                              ScratchArena& arena, PositionCorrections& out, float dt,
                              int iteration) {
  pair_kernels().relaxation_displacements(in, boundary, scratch, padded, arena, out, dt, iteration);
}
void viscosity_impulses(const NeighbourPassInputs& in, PaddedParticles& padded, ScratchArena& arena,
                        VelocityChanges& out, float dt) {
  pair_kernels().viscosity_impulses(in, padded, arena, out, dt);
}
void relax_springs(const NeighbourPassInputs& in, const std::vector<uint32_t>& index_of_id,
                   Springs& springs, PaddedParticles& padded, ScratchArena& arena,
                   PositionCorrections& out, float dt) {
  pair_kernels().relax_springs(in, index_of_id, springs, padded, arena, out, dt);
}
void resolve_collisions(Particles& p, PositionCorrections& corrections,
                        const WorldSettings& settings, const DerivedConstants& derived,
                        ThreadPool& pool, float dt) {
  pair_kernels().resolve_collisions(p, corrections, settings, derived, pool, dt);
}

}  // namespace ooze::detail

namespace ooze {

std::vector<std::string> runnable_instruction_sets() {
  std::vector<std::string> names;
  for (const detail::PairKernels* kernels : detail::runnable_pair_kernels())
    names.emplace_back(kernels->instruction_set);
  return names;
}

std::string instruction_set() {
  return detail::pair_kernels().instruction_set;
}

bool use_instruction_set(std::string_view name) {
  for (const detail::PairKernels* kernels : detail::runnable_pair_kernels())
    if (name == kernels->instruction_set) {
      detail::active_kernels().store(kernels, std::memory_order_relaxed);
      return true;
    }
  return false;
}

}  // namespace ooze
