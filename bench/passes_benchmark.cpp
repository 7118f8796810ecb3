// Micro-benchmarks of the neighbour-grid build and of each pass of a substep
// (the stage table of src/sim/substep.cpp), each pass called directly on a world that is
// in motion, plus the whole World::step() per substep for comparison.
//
// Why pass by pass: World::stage_timings() times the stages inside a real
// run, where every stage pays for the cache misses its predecessor caused and
// shares the noise of the whole step. Here one pass runs again and again on the
// same state, so a change to one pass can be measured on its own, and the sum
// of the passes can be checked against the whole step (their difference is
// what the passes leave out: the substep count, the Box2D rebuild, ...).
//
// Run: build/ooze_passes_benchmark [--benchmark_filter=relax] [--benchmark_min_time=0.5]
// OOZE_BENCH_THREADS=n sets the world's thread count (default 0: all hardware
// threads, as the sandbox and the CLI use). items_per_second is particles
// processed per second, so passes and sizes compare directly.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ooze/material.hpp"
#include "ooze/world.hpp"
#include "sim/body_engine.hpp"
#include "sim/substep.hpp"
#include "sim/world_state.hpp"

namespace {

using ooze::World;
using ooze::detail::WorldState;
namespace d = ooze::detail;

// --- Workloads --------------------------------------------------------------

// water: the plain fluid, for the grid and every fluid pass. slime: plastic
// springs with every neighbour (about 28 per particle), for the spring passes,
// whose cost is per spring. bodies: water with 100 dynamic boxes, for
// couple_bodies, whose cost is the Box2D step plus the particles near bodies.
enum class Workload { kWater, kSlime, kBodies };

const char* workload_name(Workload w) {
  switch (w) {
    case Workload::kWater:
      return "water";
    case Workload::kSlime:
      return "slime";
    case Workload::kBodies:
      return "bodies";
  }
  return "?";
}

int material_index(const std::string& name) {
  const auto& mats = ooze::builtin_materials();
  for (size_t i = 0; i < mats.size(); ++i)
    if (mats[i].name == name) return static_cast<int>(i);
  throw std::runtime_error("no built-in material " + name);
}

int threads_from_env() {
  const char* v = std::getenv("OOZE_BENCH_THREADS");
  return v ? std::atoi(v) : 0;
}

// A square tank whose lower-left quarter holds a block of n particles on the
// rest lattice: the block collapses and sloshes, so after a few steps the state
// has the mix of compressed interior, free surface and wall contacts of a real
// scene, at a size set exactly by n.
ooze::WorldConfig make_config(Workload w, int n) {
  ooze::WorldConfig c;
  c.materials = ooze::builtin_materials();
  c.threads = threads_from_env();
  const float sp = c.settings.spacing;
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const float side = 2.0f * static_cast<float>(cols) * sp;
  c.settings.width = c.settings.height = side;
  const int mat = material_index(w == Workload::kSlime ? "slime" : "water");
  c.particles.reserve(n);
  for (int k = 0; k < n; ++k) {
    const int i = k % cols, j = k / cols;
    c.particles.push_back({{(i + 0.5f) * sp, (j + 0.5f) * sp}, {}, mat});
  }
  if (w == Workload::kBodies) {
    // 10 x 10 light boxes (half the density of water) spread through the block,
    // so every body has fluid around it and rises through it. They displace
    // the particles they are placed on (World's constructor removes them).
    const float pitch = 0.5f * side / 10.0f;
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        ooze::BodyDef b;
        b.name = "box" + std::to_string(j * 10 + i);
        b.shape = ooze::BodyDef::Shape::kBox;
        b.half_extents = {0.03f, 0.03f};
        b.position = {(i + 0.5f) * pitch, (j + 0.5f) * pitch};
        b.density = 500.0f;
        b.dynamic = true;
        c.bodies.push_back(b);
      }
  }
  return c;
}

// The state every pass can change, saved once the world is in motion and put
// back before each benchmark, so that no benchmark sees what another left.
struct Snapshot {
  d::Particles p;
  d::Springs springs;
  std::vector<ooze::BodyState> bodies;
  double time = 0;
  int64_t steps = 0;
  int last_substeps = 0;
};

struct Fixture {
  std::unique_ptr<World> world;
  Snapshot snap;
  float dt = 0;  // the substep the world itself last used
  WorldState& s() { return world->state(); }
};

constexpr int kWarmupSteps = 10;

// Worlds are built and warmed up once per (workload, size) and shared by all
// benchmarks: warming a 100k-particle world takes seconds.
Fixture& fixture(Workload w, int n) {
  static std::map<std::pair<Workload, int>, std::unique_ptr<Fixture>> cache;
  std::unique_ptr<Fixture>& f = cache[{w, n}];
  if (f) return *f;
  f = std::make_unique<Fixture>();
  f->world = std::make_unique<World>(make_config(w, n));
  for (int k = 0; k < kWarmupSteps; ++k)
    f->world->step();
  if (f->world->failed())
    throw std::runtime_error(std::string(workload_name(w)) +
                             " warm-up failed: " + f->world->failure().reason);
  WorldState& s = f->s();
  f->snap = {s.p, s.springs, s.bodies, s.time, s.steps, s.last_substeps};
  f->dt = s.settings.time_step / static_cast<float>(f->world->last_substeps());
  return *f;
}

void restore(Fixture& f) {
  WorldState& s = f.s();
  s.p = f.snap.p;
  s.springs = f.snap.springs;
  s.bodies = f.snap.bodies;
  s.time = f.snap.time;
  s.steps = f.snap.steps;
  s.last_substeps = f.snap.last_substeps;
  s.failed = false;
  s.engine.reset();
}

// --- Passes -----------------------------------------------------------------

// A pass is an entry of the substep's stage table (src/sim/substep.cpp), by
// its index there.
using Pass = size_t;

const d::SubstepStage& stage(Pass p) {
  return d::substep_stages()[p];
}

Pass pass_named(const std::string& name) {
  for (Pass p = 0; p < d::substep_stage_count(); ++p)
    if (name == stage(p).name) return p;
  throw std::logic_error("no stage named " + name);
}

bool run_pass(WorldState& s, Pass p, float dt) {
  return stage(p).run(d::SubstepContext{s, dt});
}

// Brings the world to the point of a substep just before pass `stop`: the
// saved state between two steps, then the passes that precede `stop`, as
// substep() runs them (with the Box2D world World::step() would have built).
// So each pass sees what it reads in a real substep: a grid that matches the
// particles, the spring rows, predicted positions, corrections.
void prepare(Fixture& f, Pass stop) {
  restore(f);
  WorldState& s = f.s();
  if (!s.bodies.empty()) s.engine = std::make_unique<d::BodyEngine>(s);
  for (Pass p = 0; p < stop; ++p)
    if (stage(p).enabled(s)) run_pass(s, p, f.dt);
}

// Passes that only add dt times something to one array (v += dt g, x += dt v,
// v += corr / dt) are run with dt and -dt in turn: the same work every call,
// and the state oscillates instead of drifting (gravity applied ten thousand
// times would be a blow-up). The others are idempotent or relax the state
// (viscosity damps, relaxation and springs move particles towards rest,
// collisions only move particles still outside), but they move particles away
// from the cells they were binned in and bodies away from their start, so they
// are re-prepared every kReprepareEvery calls, with the clock paused.
bool alternates_sign(Pass p) {
  const std::string name = stage(p).name;
  return name == "forces" || name == "predict" || name == "velocity";
}
constexpr int kReprepareEvery = 32;

// Catches a benchmark whose repeated pass has left the physical state, which
// would make its timing meaningless (and often faster or slower).
bool physical(const WorldState& s, std::string* why) {
  const float slack = s.settings.h;
  const float limit2 = s.settings.blowup_speed * s.settings.blowup_speed;
  for (size_t i = 0; i < s.n(); ++i) {
    const float x = s.p.x[i], y = s.p.y[i];
    const float v2 = s.p.vx[i] * s.p.vx[i] + s.p.vy[i] * s.p.vy[i];
    if (!(x >= -slack && x <= s.settings.width + slack && y >= -slack &&
          y <= s.settings.height + slack)) {
      *why = "a particle left the domain";
      return false;
    }
    if (!(v2 <= limit2)) {
      *why = "a particle is faster than blowup_speed";
      return false;
    }
  }
  return true;
}

void set_common_counters(benchmark::State& state, Fixture& f) {
  WorldState& s = f.s();
  state.counters["particles"] = static_cast<double>(s.n());
  state.counters["dt_ms"] = 1e3 * f.dt;
  state.counters["threads"] = s.threads;
  if (s.springs.stored() > 0) state.counters["springs"] = static_cast<double>(s.springs.stored());
  if (!s.bodies.empty()) state.counters["bodies"] = static_cast<double>(s.bodies.size());
}

// One pass, called directly, on the state of a substep just before it. Items
// are the world's particles for every pass, couple_bodies included (which
// touches only those near bodies), so items_per_second reads as the rate at
// which the pass gets through a world of that size.
void BM_Pass(benchmark::State& state, Workload w, Pass pass) {
  Fixture& f = fixture(w, static_cast<int>(state.range(0)));
  WorldState& s = f.s();
  prepare(f, pass);
  const bool alternate = alternates_sign(pass);
  int64_t calls = 0, since_prepare = 0;
  bool healthy = true;
  for (auto _ : state) {
    if (!alternate && since_prepare == kReprepareEvery) {
      state.PauseTiming();
      prepare(f, pass);
      since_prepare = 0;
      state.ResumeTiming();
    }
    const float dt = alternate && (calls & 1) ? -f.dt : f.dt;
    healthy = run_pass(s, pass, dt) && healthy;
    benchmark::ClobberMemory();
    ++calls;
    ++since_prepare;
  }
  std::string why;
  if (!healthy) {
    state.SkipWithError(("the pass reported a failure: " + s.failure.reason).c_str());
  } else if (!physical(s, &why)) {
    state.SkipWithError(why.c_str());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(s.n()));
  set_common_counters(state, f);
}

// The counting sort of NeighbourGrid alone, without the permutation of the
// particle arrays and spring rows that sort_by_cell adds: how the grid build
// splits between binning and moving data. It leaves the grid describing an
// order the particles are not in; the next benchmark's prepare() re-sorts.
void BM_GridSort(benchmark::State& state, Workload w) {
  Fixture& f = fixture(w, static_cast<int>(state.range(0)));
  WorldState& s = f.s();
  prepare(f, pass_named("grid"));
  std::vector<uint32_t> order;
  for (auto _ : state) {
    s.grid.sort(s.p.x.data(), s.p.y.data(), s.n(), order, s.pool.get());
    benchmark::DoNotOptimize(order.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(s.n()));
  set_common_counters(state, f);
}

// The whole World::step(): every pass, the adaptive substep count and the
// Box2D world rebuilt per step. The world really evolves here (one frame per
// iteration), as in a run. substep_time is the step divided by its substeps,
// comparable with the sum of the pass benchmarks; items are particle-substeps.
void BM_Step(benchmark::State& state, Workload w) {
  Fixture& f = fixture(w, static_cast<int>(state.range(0)));
  restore(f);
  World& world = *f.world;
  int64_t substeps = 0;
  for (auto _ : state) {
    world.step();
    substeps += world.last_substeps();
  }
  std::string why;
  if (world.failed()) {
    state.SkipWithError(("the world failed: " + world.failure().reason).c_str());
  } else if (!physical(f.s(), &why)) {
    state.SkipWithError(why.c_str());
  }
  state.SetItemsProcessed(substeps * static_cast<int64_t>(world.particle_count()));
  set_common_counters(state, f);
  state.counters["substeps"] =
      benchmark::Counter(static_cast<double>(substeps), benchmark::Counter::kAvgIterations);
  // Seconds per substep: the inverse of substeps per second.
  state.counters["substep_time"] = benchmark::Counter(
      static_cast<double>(substeps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void register_benchmarks() {
  const std::vector<int64_t> sizes = {10000, 100000};
  auto sized = [&](benchmark::internal::Benchmark* b, benchmark::TimeUnit unit) {
    for (int64_t n : sizes)
      b->Arg(n);
    // The passes run on the world's thread pool: CPU time of the main thread
    // would miss the workers.
    b->UseRealTime()->Unit(unit);
  };
  auto name = [](const char* kind, const char* what, Workload w) {
    return std::string(kind) + "/" + what + "/" + workload_name(w);
  };

  sized(benchmark::RegisterBenchmark(name("grid", "grid_sort", Workload::kWater).c_str(),
                                     BM_GridSort, Workload::kWater),
        benchmark::kMicrosecond);
  // Each pass on the workload that exercises it: the grid also on slime,
  // where it permutes the spring rows too. The emit stage is left out: these
  // worlds have no sources, drains or lifetimes, so it would time an empty loop.
  const std::vector<std::pair<std::string, Workload>> passes = {
      {"grid", Workload::kWater},       {"grid", Workload::kSlime},
      {"forces", Workload::kWater},     {"viscosity", Workload::kWater},
      {"predict", Workload::kWater},    {"springs", Workload::kSlime},
      {"relaxation", Workload::kWater}, {"bodies", Workload::kBodies},
      {"collisions", Workload::kWater}, {"velocity", Workload::kWater},
  };
  for (const auto& [pass, w] : passes)
    sized(benchmark::RegisterBenchmark(name("pass", pass.c_str(), w).c_str(), BM_Pass, w,
                                       pass_named(pass)),
          benchmark::kMicrosecond);
  for (Workload w : {Workload::kWater, Workload::kSlime, Workload::kBodies})
    sized(benchmark::RegisterBenchmark(name("step", "world_step", w).c_str(), BM_Step, w),
          benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  try {
    benchmark::RunSpecifiedBenchmarks();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ooze_passes_benchmark: %s\n", e.what());
    benchmark::Shutdown();
    return 1;
  }
  benchmark::Shutdown();
  return 0;
}
