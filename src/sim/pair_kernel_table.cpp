// This copy's entry in the table of pair kernels (pair_kernels.hpp). Compiled
// with each copy of the kernels; the build keeps only this table's symbol
// global in the extra copies, so their inline functions and templates stay
// private to them and are never shared with code built for another CPU.
#include "pair_kernels.hpp"

#ifndef OOZE_ISA_NAME
#define OOZE_ISA_NAME "base"
#endif
#define OOZE_KERNEL_TABLE_NAME(isa) OOZE_KERNEL_TABLE_NAME_EXPANDED(isa)
#define OOZE_KERNEL_TABLE_NAME_EXPANDED(isa) ooze_pair_kernels_##isa

extern "C" {
extern const ooze::detail::PairKernels OOZE_KERNEL_TABLE_NAME(OOZE_ISA);
const ooze::detail::PairKernels OOZE_KERNEL_TABLE_NAME(OOZE_ISA) = {
    OOZE_ISA_NAME,
    ooze::detail::OOZE_ISA::relaxation_displacements,
    ooze::detail::OOZE_ISA::viscosity_impulses,
    ooze::detail::OOZE_ISA::relax_springs,
    ooze::detail::OOZE_ISA::resolve_collisions,
};
}
