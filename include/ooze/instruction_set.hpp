// The instruction sets the solver's pair kernels are built for, and which one
// runs. The library is built for plain x86-64 and carries copies of its
// vectorised passes for AVX2 and AVX-512, chosen when it starts; every copy
// gives the same results, bit for bit (docs/ARCHITECTURE.md, "Instruction sets").
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ooze {

// The copies this CPU can run, slowest first: "x86-64", then "avx2" and
// "avx512" where built and supported ("native" for an -DOOZE_NATIVE=ON build,
// "portable" off x86-64).
std::vector<std::string> runnable_instruction_sets();

// The copy in use: the last of runnable_instruction_sets() unless chosen.
std::string instruction_set();

// Uses the copy built for `name`. Returns false, and changes nothing, if this
// CPU cannot run it or it is not built. Call it while no world is stepping.
bool use_instruction_set(std::string_view name);

}  // namespace ooze
