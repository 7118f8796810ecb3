// A program outside the project that finds the installed package with find_package(ooze).
#include <cstdio>
#include <ooze/instruction_set.hpp>
#include <ooze/scene.hpp>
#include <ooze/stats.hpp>
#include <ooze/world.hpp>
int main() {
  ooze::Scene scene = ooze::load_scene("zero_g_drop");
  ooze::World world(scene.config);
  for (int i = 0; i < 10; ++i)
    world.step();
  std::printf("%zu particles, t = %.3f, max speed %.3f\n", world.particle_count(), world.time(),
              ooze::compute_stats(world).max_speed);
  // The installed library carries every copy of its pair kernels.
  std::printf("pair kernels:");
  for (const std::string& name : ooze::runnable_instruction_sets())
    std::printf(" %s", name.c_str());
  std::printf("; in use: %s\n", ooze::instruction_set().c_str());
}
