// Dataset specs (docs/DATASETS.md): a JSON file that describes a family of
// randomised scenes and how their trajectories are saved for training learned
// simulators. Checked as strictly as scenes: a DatasetSpec comes back whole,
// or a SceneLoadError lists every problem with its file, line and column.
// Trajectory k of a split is drawn from its own seeded stream, so it is the
// same scene on any machine, in any order.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ooze/scene.hpp"

namespace ooze {

struct Range1 {
  double min = 0, max = 0;
};

// Blocks of fluid placed at random: how many, their shape, size, place,
// material and initial velocity, each drawn uniformly from its range.
struct RandomBlocks {
  int count_min = 0, count_max = 0;
  std::vector<std::string> shapes;     // "rectangle", "circle"
  Range1 size;                         // m: a rectangle's width and height, a circle's diameter
  Vec2 region_min, region_max;         // m: where the blocks lie, whole
  Vec2 velocity_min, velocity_max;     // m/s
  std::vector<std::string> materials;  // names
};

// Rigid bodies dropped at random (none unless asked for).
struct RandomBodies {
  int count_min = 0, count_max = 0;
  std::vector<std::string> shapes;  // "box", "circle"
  Range1 size;                      // m: a box's width and height, a circle's diameter
  Range1 density;                   // kg/m^3
};

struct GravityChange {
  double time = 0;  // s: from this simulated time on
  Vec2 gravity;     // m/s^2
};

enum class Split { kTrain, kValid, kTest };
const char* split_name(Split split);

struct DatasetSpec {
  std::string name;
  std::string origin;          // the file it came from, for messages
  std::string text;            // the spec as written: what a worker elsewhere parses again
  Scene base;                  // the template scene with none of the random parts
  std::string scene_template;  // its JSON, to which each trajectory adds its random parts
  RandomBlocks blocks;
  RandomBodies bodies;
  std::vector<GravityChange> gravity_changes;  // ascending in time
  int frames = 0;                              // saved frames per trajectory, the first at t = 0
  int write_every = 0;                         // steps between saved frames
  double dt = 0;                               // s between saved frames: write_every * time_step
  std::map<Split, int> trajectories;
  uint64_t seed = 0;
  std::string format;  // "lagrangebench" or "gns"
  bool boundary_particles = false;
  bool normalise = false;
  bool material_property = false;  // gns: each particle's density over water's as a feature
  // The particle type of each material of base.config.materials (index) and
  // of boundary particles: the table of the graph-network datasets.
  std::vector<int> material_types;
  static constexpr int kRigidType = 0, kBoundaryType = 3, kWaterType = 5, kSandType = 6,
                       kGoopType = 7;
};

// Throws SceneLoadError.
DatasetSpec load_dataset_spec(const std::string& path);
DatasetSpec parse_dataset_spec(const std::string& json_text, const std::string& origin);

// The scene of trajectory index of a split: the template with its random
// blocks and bodies drawn from the stream of (seed, split, index).
Scene trajectory_scene(const DatasetSpec& spec, Split split, int index);

}  // namespace ooze
