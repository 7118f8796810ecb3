// libFuzzer target: state files through World::load.
//
// The first byte picks the mode. Odd: the input is the whole file, as a
// damaged or hostile file would be. Even: the rest is a payload, wrapped in a
// valid header and checksum (FNV-1a, as state_file.cpp computes it), so the
// mutations reach the deserializer and its consistency checks instead of
// stopping at the checksum. Either way the file loads or is refused with a
// StateFileError; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include "ooze/memory_budget.hpp"
#include "ooze/world.hpp"

namespace {

uint64_t fnv1a(const std::string& data) {
  uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string wrapped(const std::string& payload) {
  const char magic[8] = {'O', 'O', 'Z', 'E', 'S', 'T', 'A', 'T'};
  const uint32_t version = ooze::World::kStateFileVersion;
  const uint64_t size = payload.size(), checksum = fnv1a(payload);
  std::string file(magic, sizeof magic);
  file.append(reinterpret_cast<const char*>(&version), sizeof version);
  file.append(reinterpret_cast<const char*>(&size), sizeof size);
  file += payload;
  file.append(reinterpret_cast<const char*>(&checksum), sizeof checksum);
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ooze::set_memory_limit(64e6);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::istringstream in(data[0] % 2 ? rest : wrapped(rest));
  try {
    ooze::World world = ooze::World::load(in);
    world.set_threads(1);
    world.step();  // a state that loads must also step
  } catch (const ooze::StateFileError&) {
  }
  return 0;
}
