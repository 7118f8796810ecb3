// The workloads of `ooze bench` (issue 5): a dam break whose column of N
// particles fills the lower-left quarter of a square tank, in water, in slime
// (plastic springs), or in water with 100 dynamic boxes.
#pragma once

#include <string>

#include "ooze/world_config.hpp"

namespace ooze::cli {

enum class Workload { kWater, kSlime, kBodies };

bool parse_workload(const std::string& name, Workload* out);
const char* workload_name(Workload w);

// The world for N particles (exactly N) on `threads` threads; substeps > 0 fixes
// the count per step, 0 leaves it adaptive.
WorldConfig make_bench_config(Workload workload, size_t particles, int threads, int substeps);

}  // namespace ooze::cli
