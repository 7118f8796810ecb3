// libFuzzer target: scene text through the scene loader (parse_scene).
//
// Any input either loads or is refused with a SceneLoadError; anything else (a
// crash, a sanitizer report, another exception, a hang, memory past
// -rss_limit_mb) is a bug. Worlds are held to 64 MB (memory_budget.hpp), so a
// scene asking for millions of particles is refused, not filled.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ooze/memory_budget.hpp"
#include "ooze/scene.hpp"
#include "ooze/world.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ooze::set_memory_limit(64e6);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    ooze::Scene scene = ooze::parse_scene(text, "fuzz.json");
    // What loads must also be what the World accepts: check says ok only where run runs.
    scene.config.threads = 1;
    const ooze::World world(scene.config);
  } catch (const ooze::SceneLoadError&) {
  }
  return 0;
}
