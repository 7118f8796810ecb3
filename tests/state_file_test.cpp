// Save, load and continue is bit-identical to an uninterrupted run; bad files
// are refused with a clear message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <sstream>

#include "sim/world_state.hpp"
#include "test_support.hpp"

namespace ooze::test {
namespace {

WorldConfig busy_config() {
  WorldConfig c = make_config(2.0f, 1.5f);
  c.settings.mirror_walls = true;
  add_rectangle(c, material_index("water"), 0.0f, 0.0f, 0.5f, 0.6f);
  add_rectangle(c, material_index("slime"), 1.2f, 0.0f, 1.5f, 0.4f);
  Source src;
  src.position = {1.0f, 1.2f};
  src.material = material_index("oil");
  src.rate = 300;
  src.lifetime = 0.5f;
  src.spread = 0.4f;
  c.sources.push_back(src);
  Drain drain;
  drain.center = {1.9f, 0.1f};
  drain.half_extents = {0.1f, 0.1f};
  c.drains.push_back(drain);
  Obstacle peg;
  peg.shape = Obstacle::Shape::kCircle;
  peg.center = {0.8f, 0.2f};
  peg.radius = 0.08f;
  c.obstacles.push_back(peg);
  return c;
}

TEST(StateFile, SaveLoadAndContinueGivesTheSameHash) {
  World straight(busy_config());
  for (int k = 0; k < 40; ++k)
    straight.step();

  World first(busy_config());
  for (int k = 0; k < 20; ++k)
    first.step();
  std::stringstream file;
  first.save(file);
  World resumed = World::load(file);
  EXPECT_EQ(resumed.state_hash(), first.state_hash());
  EXPECT_EQ(resumed.time(), first.time());
  resumed.set_threads(1);  // and the thread count does not matter either
  for (int k = 0; k < 20; ++k)
    resumed.step();
  EXPECT_GT(resumed.spring_count(), 0u);
  EXPECT_EQ(resumed.step_count(), straight.step_count());
  EXPECT_EQ(resumed.state_hash(), straight.state_hash());
}

std::string saved_bytes() {
  World w(busy_config());
  w.step();
  std::stringstream file;
  w.save(file);
  return file.str();
}

std::string load_error(const std::string& bytes) {
  std::stringstream in(bytes);
  try {
    World::load(in);
  } catch (const StateFileError& e) {
    return e.what();
  }
  return "";
}

TEST(StateFile, RefusesAFileThatIsNotAState) {
  EXPECT_NE(load_error("{\"domain\": {}}").find("not an Ooze state file"), std::string::npos);
  EXPECT_NE(load_error("").find("not an Ooze state file"), std::string::npos);
}

TEST(StateFile, RefusesAnotherFormatVersion) {
  std::string bytes = saved_bytes();
  bytes[8] = 99;
  EXPECT_NE(load_error(bytes).find("version 99"), std::string::npos);
}

TEST(StateFile, RefusesADamagedOrTruncatedFile) {
  std::string bytes = saved_bytes();
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x40;
  EXPECT_NE(load_error(flipped).find("damaged"), std::string::npos);
  EXPECT_NE(load_error(bytes.substr(0, bytes.size() - 5)).find("damaged"), std::string::npos);
  EXPECT_NE(load_error(bytes.substr(0, 15)).find("damaged"), std::string::npos);
}

// Rewrites the checksum after a change, as a forged (not damaged) file would.
std::string with_valid_checksum(std::string bytes) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 20; i + 8 < bytes.size(); ++i) {
    h ^= static_cast<unsigned char>(bytes[i]);
    h *= 1099511628211ull;
  }
  std::memcpy(&bytes[bytes.size() - 8], &h, 8);
  return bytes;
}

TEST(StateFile, RefusesAForgedFileWithAnImpossibleValue) {
  std::string bytes = saved_bytes();
  EXPECT_EQ(load_error(with_valid_checksum(bytes)), "");  // the checksum is computed right
  // The material spring mode of "water" (the first material) sits after its
  // name and its colour: set it to 7.
  const std::string name = "water";
  const size_t at = bytes.find(name) + name.size() + sizeof(Color);
  bytes[at] = 7;
  EXPECT_NE(load_error(with_valid_checksum(bytes)).find("spring mode"), std::string::npos);
}

// The per-id arrays grow with the next id, which a forged file can set to
// four billion over a handful of particles (found by the state fuzzer: a
// 1.9 GB allocation). It is held to the memory limit before anything is
// allocated, and refused with the memory message.
TEST(StateFile, RefusesANextIdThatWouldTakeTheMachinesMemory) {
  World w(busy_config());
  w.step();
  const uint32_t next_id = w.state().next_id;
  std::stringstream a, b;
  w.save(a);
  w.state().next_id = next_id + 1;  // the next id is where a holds it and b one more
  w.save(b);
  std::string bytes = a.str();
  const std::string other = b.str();
  size_t at = 0;
  for (; at + 4 <= std::min(bytes.size(), other.size()); ++at) {
    uint32_t in_a = 0, in_b = 0;
    std::memcpy(&in_a, &bytes[at], 4);
    std::memcpy(&in_b, &other[at], 4);
    if (in_a == next_id && in_b == next_id + 1) break;
  }
  ASSERT_LT(at + 4, bytes.size()) << "the next id was not found in the file";
  const uint32_t forged = 4000000000u;
  std::memcpy(&bytes[at], &forged, sizeof forged);
  const std::string error = load_error(with_valid_checksum(bytes));
  EXPECT_NE(error.find("needs about"), std::string::npos) << error;
  EXPECT_NE(error.find("more than the limit"), std::string::npos) << error;
}

// Found by the state fuzzer: two particles with one id passed the checks, and
// the first spring pass read past the end of the spring pages.
TEST(StateFile, RefusesTwoParticlesWithOneId) {
  World w(busy_config());
  w.step();
  w.state().p.id[1] = w.state().p.id[0];
  std::stringstream file;
  w.save(file);
  EXPECT_NE(load_error(file.str()).find("two particles with one id"), std::string::npos)
      << load_error(file.str());
}

// A material parameter is held to the range a scene holds it to
// (material_parameters.hpp): water's density, the first declared, made -5.
TEST(StateFile, RefusesAForgedMaterialParameterOutOfItsRange) {
  std::string bytes = saved_bytes();
  const std::string name = "water";
  const size_t at = bytes.find(name) + name.size() + sizeof(Color) + sizeof(SpringMode);
  float density = 0;
  std::memcpy(&density, &bytes[at], sizeof density);
  ASSERT_EQ(density, 1000.0f);  // the layout is as read here
  const float forged = -5.0f;
  std::memcpy(&bytes[at], &forged, sizeof forged);
  EXPECT_NE(load_error(with_valid_checksum(bytes)).find("\"water\": density must be > 0, got -5"),
            std::string::npos)
      << load_error(with_valid_checksum(bytes));
}

// A stream that cannot seek, as a pipe: load cannot measure it first.
class PipeBuffer : public std::stringbuf {
 public:
  explicit PipeBuffer(const std::string& bytes) : std::stringbuf(bytes) {}

 protected:
  pos_type seekoff(off_type, std::ios_base::seekdir, std::ios_base::openmode) override {
    return pos_type(off_type(-1));
  }
  pos_type seekpos(pos_type, std::ios_base::openmode) override { return pos_type(off_type(-1)); }
};

std::string load_error_from_pipe(const std::string& bytes) {
  PipeBuffer buffer(bytes);
  std::istream in(&buffer);
  try {
    World::load(in);
  } catch (const StateFileError& e) {
    return e.what();
  }
  return "";
}

// The payload size sits after the magic (8 bytes) and the version (4).
std::string with_payload_size(std::string bytes, uint64_t size) {
  std::memcpy(&bytes[12], &size, sizeof size);
  return bytes;
}

TEST(StateFile, APayloadSizeBeyondTheFileIsRefusedBeforeAnythingIsAllocated) {
  const std::string bytes = saved_bytes();
  EXPECT_EQ(load_error_from_pipe(bytes), "");  // a pipe loads as a file does
  const uint64_t huge = 32ull << 30;           // one flipped bit away from a real size
  EXPECT_NE(
      load_error(with_payload_size(bytes, huge)).find("header gives a payload of 34359738368"),
      std::string::npos);
  // Through a pipe the payload is read as it arrives: the file runs out first.
  EXPECT_NE(load_error_from_pipe(with_payload_size(bytes, huge)).find("truncated"),
            std::string::npos);
}

TEST(StateFile, RefusesBytesAfterItsEnd) {
  const std::string bytes = saved_bytes();
  EXPECT_NE(load_error(bytes + bytes).find("damaged"), std::string::npos);
  EXPECT_NE(load_error_from_pipe(bytes + bytes).find("bytes after its end"), std::string::npos);
  EXPECT_NE(load_error_from_pipe(bytes + "x").find("bytes after its end"), std::string::npos);
}

// A forged file is checked as strictly as a scene: settings that would hang
// the first step are refused.
TEST(StateFile, RefusesForgedSettingsThatWouldHangOrOverflow) {
  const std::string bytes = saved_bytes();
  // The payload (from byte 20) opens with width, height, gravity, h, spacing
  // and time_step (7 floats), then the substep policy: fixed, min, max, cfl.
  const size_t substeps = 20 + 7 * sizeof(float);
  auto with_ints = [&](size_t at, std::initializer_list<int32_t> values) {
    std::string b = bytes;
    for (const int32_t v : values) {
      std::memcpy(&b[at], &v, sizeof v);
      at += sizeof v;
    }
    return with_valid_checksum(b);
  };
  EXPECT_NE(load_error(with_ints(substeps, {0, 0, 0})).find("substep"), std::string::npos);
  EXPECT_NE(load_error(with_ints(substeps, {2000000000})).find("substep"), std::string::npos);
  std::string infinite = bytes;
  const float inf = std::numeric_limits<float>::infinity();
  std::memcpy(&infinite[20], &inf, sizeof inf);  // the width
  EXPECT_NE(load_error(with_valid_checksum(infinite)).find("bad settings"), std::string::npos);
}

// A flag is saved as a byte, and only 0 and 1 are flags: any other value read
// into a bool is undefined. The relaxation's `normalised` flag follows the
// substep policy and the iteration count in the payload.
TEST(StateFile, RefusesAFlagByteThatIsNeitherZeroNorOne) {
  const std::string bytes = saved_bytes();
  const size_t normalised = 20 + 7 * sizeof(float) + sizeof(SubstepPolicy) + sizeof(int);
  ASSERT_EQ(bytes[normalised], 1);  // the default policy is normalised
  std::string other = bytes;
  other[normalised] = 0;
  EXPECT_EQ(load_error(with_valid_checksum(other)), "");
  other[normalised] = 2;
  EXPECT_NE(load_error(with_valid_checksum(other)).find("flag value"), std::string::npos);
}

// Found by tests/fuzz/state_fuzzer.cpp: a forged particle 4e21 m away loaded,
// and the next step cast its cell to an int out of range (undefined). A state
// holds what a run can reach: particles inside the walls, finite velocities.
TEST(StateFile, RefusesAParticleOutsideTheDomainOrNotFinite) {
  World w(busy_config());
  w.step();
  std::stringstream file;
  w.save(file);
  const std::string bytes = file.str();
  // The particles' x coordinates are stored in index order, as x() holds them.
  std::string x_bytes(reinterpret_cast<const char*>(w.x()), 8 * sizeof(float));
  const size_t at = bytes.find(x_bytes);
  ASSERT_NE(at, std::string::npos);
  for (const float bad : {4e21f, -0.5f, std::numeric_limits<float>::quiet_NaN()}) {
    std::string forged = bytes;
    std::memcpy(&forged[at], &bad, sizeof bad);
    EXPECT_NE(load_error(with_valid_checksum(forged)).find("a particle outside the domain"),
              std::string::npos)
        << bad;
  }
}

TEST(StateFile, LoadFileNamesThePath) {
  try {
    World::load_file("/nonexistent/state.bin");
    FAIL();
  } catch (const StateFileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/state.bin"), std::string::npos);
  }
}

}  // namespace
}  // namespace ooze::test
