// libFuzzer target: dataset spec text through the spec reader
// (parse_dataset_spec) and the scene of its first trajectory.
//
// Any input either loads or is refused with a SceneLoadError; anything else is
// a bug. What loads must draw a scene that the World accepts, within the 64 MB
// the worlds are held to.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "ooze/dataset_spec.hpp"
#include "ooze/memory_budget.hpp"
#include "ooze/world.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ooze::set_memory_limit(64e6);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ooze::DatasetSpec spec = ooze::parse_dataset_spec(text, "fuzz.json");
    ooze::Scene scene = ooze::trajectory_scene(spec, ooze::Split::kTrain, 0);
    scene.config.threads = 1;
    const ooze::World world(scene.config);
  } catch (const ooze::SceneLoadError&) {
  }
  return 0;
}
