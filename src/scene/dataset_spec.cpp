// Dataset specs: the JSON schema of docs/DATASETS.md, read with the scene
// readers (every problem found in one pass, each at its line and column), and
// the random scenes of its trajectories.
#include "ooze/dataset_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "issues.hpp"
#include "json_locator.hpp"
#include "json_reader.hpp"
#include "scene_schema.hpp"
#include "suggest.hpp"

namespace ooze {

const char* split_name(Split split) {
  switch (split) {
    case Split::kTrain:
      return "train";
    case Split::kValid:
      return "valid";
    case Split::kTest:
      return "test";
  }
  return "?";
}

namespace {

// The most steps between two saved frames (DatasetSpec::write_every).
constexpr int kMaxStepsBetweenFrames = 1000000;

using scene_impl::IssueLog;
using scene_impl::Json;
using scene_impl::ObjectReader;
using scene_impl::Range;
using scene_impl::ValueReader;

// A trajectory's particles live in memory until they are written.
constexpr double kMaxTrajectoryBytes = 2.0 * 1024 * 1024 * 1024;
constexpr int kMaxTrajectories = 100000;
constexpr int kMaxItems = 64;  // random blocks or bodies in one scene

// Reads a spec key by key. Problems in the template scene come back from the
// scene reader with paths inside "scene"; they are placed in the spec's text.
class SpecReader {
 public:
  SpecReader(const std::string& origin, const scene_impl::JsonLocator& locator, IssueLog& log)
      : origin_(origin), locator_(locator), log_(log), values_(log) {}

  DatasetSpec read(const Json& doc, const std::string& default_name);

 private:
  void read_template(ObjectReader& top, DatasetSpec& spec);
  std::optional<Range1> range(ObjectReader& o, const std::string& key, Range allowed);
  std::optional<std::pair<int, int>> count(ObjectReader& o);
  std::vector<std::string> names(ObjectReader& o, const std::string& key,
                                 const std::vector<std::string>& choices);
  void read_blocks(ObjectReader& top, DatasetSpec& spec);
  void read_bodies(ObjectReader& top, DatasetSpec& spec);
  void read_gravity_changes(ObjectReader& top, DatasetSpec& spec);
  void read_trajectory(ObjectReader& top, DatasetSpec& spec);
  void read_splits(ObjectReader& top, DatasetSpec& spec);
  void read_output(ObjectReader& top, DatasetSpec& spec);
  void check_size(const DatasetSpec& spec);

  const std::string& origin_;
  const scene_impl::JsonLocator& locator_;
  IssueLog& log_;
  ValueReader values_;
};

DatasetSpec SpecReader::read(const Json& doc, const std::string& default_name) {
  DatasetSpec spec;
  ObjectReader top(values_, doc, "",
                   {"name", "description", "scene", "blocks", "bodies", "gravity_changes",
                    "trajectory", "splits", "seed", "output"});
  if (!top.ok()) return spec;
  spec.name = top.string("name").value_or(default_name);
  top.string("description");
  read_template(top, spec);
  read_blocks(top, spec);
  read_bodies(top, spec);
  read_gravity_changes(top, spec);
  read_trajectory(top, spec);
  read_splits(top, spec);
  if (const Json* seed = top.get("seed"))
    spec.seed = values_.unsigned_integer(*seed, "seed").value_or(0);
  read_output(top, spec);
  top.finish();
  if (log_.empty()) check_size(spec);
  return spec;
}

void SpecReader::read_template(ObjectReader& top, DatasetSpec& spec) {
  const Json* scene = top.require("scene");
  if (!scene || !values_.expect_object(*scene, "scene")) return;
  // Particles may not appear or vanish along a trajectory: its arrays are T x N.
  for (const char* key : {"sources", "drains"})
    if (scene->contains(key))
      log_.at_key(std::string("scene.") + key,
                  std::string(key) +
                      " are refused in a dataset: a trajectory keeps the same particles from "
                      "its first frame to its last, and they would add or remove some");
  spec.scene_template = scene->dump();
  IssueLog inner(origin_, nullptr);
  spec.base = scene_impl::read_scene(*scene, spec.name, inner);
  for (SceneIssue issue : inner.sorted()) {
    issue.path = issue.path.empty() ? "scene" : "scene." + issue.path;
    const scene_impl::TextPosition p = locator_.value(issue.path);
    issue.line = p.line;
    issue.column = p.column;
    log_.add(std::move(issue));
  }
}

std::optional<Range1> SpecReader::range(ObjectReader& o, const std::string& key, Range allowed) {
  const Json* v = o.require(key);
  if (!v) return std::nullopt;
  auto pair = values_.numbers(*v, o.path(key), 2, "[min, max]", allowed);
  if (!pair) return std::nullopt;
  if ((*pair)[0] > (*pair)[1]) {
    log_.at_value(o.path(key), "min must not exceed max");
    return std::nullopt;
  }
  return Range1{(*pair)[0], (*pair)[1]};
}

std::optional<std::pair<int, int>> SpecReader::count(ObjectReader& o) {
  auto r = range(o, "count", {Range::Bound::kClosed, 0, Range::Bound::kClosed, kMaxItems});
  if (!r) return std::nullopt;
  if (r->min != std::floor(r->min) || r->max != std::floor(r->max)) {
    log_.at_value(o.path("count"), "must be two whole numbers");
    return std::nullopt;
  }
  return std::make_pair(static_cast<int>(r->min), static_cast<int>(r->max));
}

std::vector<std::string> SpecReader::names(ObjectReader& o, const std::string& key,
                                           const std::vector<std::string>& choices) {
  std::vector<std::string> out;
  const Json* v = o.require(key);
  if (!v || !values_.expect_array(*v, o.path(key))) return out;
  if (v->empty()) log_.at_value(o.path(key), "must list at least one");
  for (size_t i = 0; i < v->size(); ++i)
    if (auto name = values_.choice((*v)[i], o.path(key) + "[" + std::to_string(i) + "]", choices))
      out.push_back(*name);
  return out;
}

void SpecReader::read_blocks(ObjectReader& top, DatasetSpec& spec) {
  const Json* v = top.require("blocks");
  if (!v) return;
  ObjectReader o(values_, *v, "blocks",
                 {"count", "shapes", "size", "region", "velocity", "materials"});
  if (!o.ok()) return;
  RandomBlocks& b = spec.blocks;
  if (auto c = count(o)) std::tie(b.count_min, b.count_max) = *c;
  b.shapes = names(o, "shapes", {"rectangle", "circle"});
  if (auto s = range(o, "size", Range::positive())) b.size = *s;
  std::vector<std::string> known;
  for (const Material& m : spec.base.config.materials)
    known.push_back(m.name);
  b.materials = names(o, "materials", known);
  const WorldSettings& set = spec.base.config.settings;
  b.region_min = {0, 0};
  b.region_max = {set.width, set.height};
  if (const Json* region = o.get("region")) {
    ObjectReader r(values_, *region, "blocks.region", {"min", "max"});
    if (auto lo = r.required_vec2("min")) b.region_min = *lo;
    if (auto hi = r.required_vec2("max")) b.region_max = *hi;
    r.finish();
  }
  const double need = b.size.max;
  if (b.region_max.x - b.region_min.x < need || b.region_max.y - b.region_min.y < need)
    log_.at_value(o.path(o.get("region") ? "region" : "size"),
                  "the region must hold the largest block (" + scene_impl::format_number(need) +
                      " m across)");
  if (b.region_min.x < 0 || b.region_min.y < 0 || b.region_max.x > set.width ||
      b.region_max.y > set.height)
    log_.at_value(o.path("region"), "must lie inside the domain");
  if (const Json* vel = o.get("velocity")) {
    ObjectReader r(values_, *vel, "blocks.velocity", {"min", "max"});
    if (auto lo = r.required_vec2("min")) b.velocity_min = *lo;
    if (auto hi = r.required_vec2("max")) b.velocity_max = *hi;
    r.finish();
    if (b.velocity_min.x > b.velocity_max.x || b.velocity_min.y > b.velocity_max.y)
      log_.at_value("blocks.velocity", "min must not exceed max");
  }
  o.finish();
}

void SpecReader::read_bodies(ObjectReader& top, DatasetSpec& spec) {
  const Json* v = top.get("bodies");
  if (!v) return;
  ObjectReader o(values_, *v, "bodies", {"count", "shapes", "size", "density"});
  if (!o.ok()) return;
  RandomBodies& b = spec.bodies;
  if (auto c = count(o)) std::tie(b.count_min, b.count_max) = *c;
  b.shapes = names(o, "shapes", {"box", "circle"});
  if (auto s = range(o, "size", Range::positive())) b.size = *s;
  if (auto d = range(o, "density", Range::positive())) b.density = *d;
  // They are placed in the blocks' region.
  const RandomBlocks& blocks = spec.blocks;
  if (b.size.max > blocks.region_max.x - blocks.region_min.x ||
      b.size.max > blocks.region_max.y - blocks.region_min.y)
    log_.at_value(o.path("size"), "the blocks' region must hold the largest body (" +
                                      scene_impl::format_number(b.size.max) + " m across)");
  o.finish();
}

void SpecReader::read_gravity_changes(ObjectReader& top, DatasetSpec& spec) {
  const Json* v = top.get("gravity_changes");
  if (!v || !values_.expect_array(*v, "gravity_changes")) return;
  for (size_t i = 0; i < v->size(); ++i) {
    const std::string path = "gravity_changes[" + std::to_string(i) + "]";
    ObjectReader o(values_, (*v)[i], path, {"time", "gravity"});
    auto time = o.required_number("time", Range::non_negative());
    auto gravity = o.required_vec2("gravity");
    o.finish();
    if (!time || !gravity) continue;
    if (!spec.gravity_changes.empty() && *time <= spec.gravity_changes.back().time)
      log_.at_value(o.path("time"), "must be later than the change before it");
    spec.gravity_changes.push_back({*time, *gravity});
  }
}

void SpecReader::read_trajectory(ObjectReader& top, DatasetSpec& spec) {
  const Json* v = top.require("trajectory");
  if (!v) return;
  ObjectReader o(values_, *v, "trajectory", {"frames", "dt"});
  // Three frames at least: an acceleration is a second difference.
  spec.frames = static_cast<int>(
      o.required_number("frames", {Range::Bound::kClosed, 3, Range::Bound::kClosed, 100000})
          .value_or(0));
  if (const Json* f = o.get("frames"); f && f->is_number() && f->get<double>() != spec.frames)
    log_.at_value(o.path("frames"), "must be a whole number");
  const auto dt = o.required_number("dt", Range::positive());
  o.finish();
  if (!dt) return;
  const double step = spec.base.config.settings.time_step;
  const double steps = std::round(*dt / step);
  // write_every is an int: a frame at most kMaxStepsBetweenFrames steps after the last.
  if (steps > kMaxStepsBetweenFrames) {
    log_.at_value(o.path("dt"), "must be at most " + std::to_string(kMaxStepsBetweenFrames) +
                                    " of the scene's time steps (" +
                                    scene_impl::format_number(step) + " s), got " +
                                    scene_impl::format_number(*dt));
    return;
  }
  if (steps < 1 || std::fabs(steps * step - *dt) > 1e-6 * *dt) {
    log_.at_value(o.path("dt"), "must be a whole number of the scene's time steps (" +
                                    scene_impl::format_number(step) + " s), got " +
                                    scene_impl::format_number(*dt));
    return;
  }
  spec.write_every = static_cast<int>(steps);
  spec.dt = steps * step;
}

void SpecReader::read_splits(ObjectReader& top, DatasetSpec& spec) {
  const Json* v = top.require("splits");
  if (!v) return;
  ObjectReader o(values_, *v, "splits", {"train", "valid", "test"});
  const Range counts{Range::Bound::kClosed, 0, Range::Bound::kClosed, kMaxTrajectories};
  for (Split s : {Split::kTrain, Split::kValid, Split::kTest})
    spec.trajectories[s] = static_cast<int>(o.integer(split_name(s), counts).value_or(0));
  if (spec.trajectories[Split::kTrain] < 1)
    log_.at_value("splits", "needs at least one train trajectory");
  o.finish();
}

int default_type(const Material& m) {
  if (m.name == "sand") return DatasetSpec::kSandType;
  return m.springs == SpringMode::kNone ? DatasetSpec::kWaterType : DatasetSpec::kGoopType;
}

void SpecReader::read_output(ObjectReader& top, DatasetSpec& spec) {
  for (const Material& m : spec.base.config.materials)
    spec.material_types.push_back(default_type(m));
  spec.format = "lagrangebench";
  const Json* v = top.get("output");
  if (!v) return;
  ObjectReader o(
      values_, *v, "output",
      {"format", "boundary_particles", "normalise", "material_property", "particle_types"});
  spec.format = o.choice("format", {"lagrangebench", "gns"}).value_or("lagrangebench");
  spec.boundary_particles = o.boolean("boundary_particles").value_or(false);
  spec.normalise = o.boolean("normalise").value_or(false);
  spec.material_property = o.boolean("material_property").value_or(false);
  if (spec.material_property && spec.format != "gns")
    log_.at_value("output.material_property",
                  "applies to the gns format (LagrangeBench files carry each particle's "
                  "material as <trajectory>/material)");
  if (const Json* types = o.get("particle_types");
      types && values_.expect_object(*types, "output.particle_types")) {
    for (const auto& item : types->items()) {
      const std::string name = item.key();
      const Json& value = item.value();
      const std::string path = "output.particle_types." + name;
      const auto& mats = spec.base.config.materials;
      auto it =
          std::find_if(mats.begin(), mats.end(), [&](const Material& m) { return m.name == name; });
      if (it == mats.end()) {
        log_.at_key(path, "no material \"" + name + "\" in the scene");
        continue;
      }
      if (auto t =
              values_.integer(value, path, {Range::Bound::kClosed, 0, Range::Bound::kClosed, 9}))
        spec.material_types[it - mats.begin()] = static_cast<int>(*t);
    }
  }
  o.finish();
}

// A trajectory is held whole in memory before it is written: refuse one that
// could not be, before anything runs.
void SpecReader::check_size(const DatasetSpec& spec) {
  const double spacing = spec.base.config.settings.spacing;
  const double per_block = spec.blocks.size.max * spec.blocks.size.max / (spacing * spacing);
  const double particles =
      static_cast<double>(spec.base.config.particles.size()) + spec.blocks.count_max * per_block;
  const double bytes = particles * spec.frames * 2 * sizeof(float);
  if (bytes > kMaxTrajectoryBytes)
    log_.at_value("trajectory.frames",
                  "a trajectory of up to " + scene_impl::format_number(std::round(particles)) +
                      " particles and " + std::to_string(spec.frames) + " frames would need " +
                      scene_impl::format_number(std::round(bytes / (1 << 20))) +
                      " MiB, more than the 2 GiB one trajectory may take");
}

// SplitMix64 (Steele, Lea & Flood 2014): integers only, the same on every machine.
class Stream {
 public:
  explicit Stream(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double in(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) {  // [lo, hi]
    return lo + static_cast<int>(uniform() * (hi - lo + 1));
  }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[static_cast<size_t>(integer(0, static_cast<int>(v.size()) - 1))];
  }

 private:
  uint64_t state_;
};

uint64_t stream_seed(uint64_t seed, Split split, int index) {
  Stream mix(seed);
  Stream second(mix.next() ^ (static_cast<uint64_t>(split) << 32) ^ static_cast<uint32_t>(index));
  return second.next();
}

struct Box {
  Vec2 lo, hi;
  bool overlaps(const Box& o, float margin) const {
    return lo.x < o.hi.x + margin && o.lo.x < hi.x + margin && lo.y < o.hi.y + margin &&
           o.lo.y < hi.y + margin;
  }
};

// A place for an item of the given size inside the region, clear of the
// others; false when 100 draws found none (the scene then has one item fewer).
bool place(Stream& rng, Vec2 size, Vec2 region_min, Vec2 region_max, float margin,
           std::vector<Box>& taken, Box* out) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const float x = static_cast<float>(rng.in(region_min.x, region_max.x - size.x));
    const float y = static_cast<float>(rng.in(region_min.y, region_max.y - size.y));
    const Box b{{x, y}, {x + size.x, y + size.y}};
    if (std::none_of(taken.begin(), taken.end(),
                     [&](const Box& t) { return b.overlaps(t, margin); })) {
      taken.push_back(b);
      *out = b;
      return true;
    }
  }
  return false;
}

// A box around the body at any angle: its circumscribed circle's.
Box body_box(const BodyDef& b) {
  float r = b.radius;
  if (b.shape == BodyDef::Shape::kBox) r = std::hypot(b.half_extents.x, b.half_extents.y);
  if (b.shape == BodyDef::Shape::kPolygon) {
    r = 0;
    for (Vec2 v : b.vertices)
      r = std::max(r, std::hypot(v.x, v.y));
  }
  return {{b.position.x - r, b.position.y - r}, {b.position.x + r, b.position.y + r}};
}

Json random_blocks(const DatasetSpec& spec, Stream& rng, std::vector<Box>& taken) {
  const RandomBlocks& r = spec.blocks;
  const float margin = spec.base.config.settings.spacing;
  Json blocks = Json::array();
  const int n = rng.integer(r.count_min, r.count_max);
  for (int k = 0; k < n; ++k) {
    const std::string shape = rng.pick(r.shapes);
    const std::string material = rng.pick(r.materials);
    Vec2 size{static_cast<float>(rng.in(r.size.min, r.size.max)), 0};
    size.y = shape == "circle" ? size.x : static_cast<float>(rng.in(r.size.min, r.size.max));
    const Json velocity = {rng.in(r.velocity_min.x, r.velocity_max.x),
                           rng.in(r.velocity_min.y, r.velocity_max.y)};
    Box b;
    if (!place(rng, size, r.region_min, r.region_max, margin, taken, &b)) continue;
    Json block = {{"shape", shape}, {"material", material}, {"velocity", velocity}};
    if (shape == "circle") {
      block["center"] = {0.5 * (b.lo.x + b.hi.x), 0.5 * (b.lo.y + b.hi.y)};
      block["radius"] = 0.5 * size.x;
    } else {
      block["min"] = {b.lo.x, b.lo.y};
      block["max"] = {b.hi.x, b.hi.y};
    }
    blocks.push_back(block);
  }
  return blocks;
}

Json random_bodies(const DatasetSpec& spec, Stream& rng, std::vector<Box>& taken) {
  const RandomBodies& r = spec.bodies;
  Json bodies = Json::array();
  if (r.count_max == 0) return bodies;
  const float margin = spec.base.config.settings.spacing;
  const int n = rng.integer(r.count_min, r.count_max);
  for (int k = 0; k < n; ++k) {
    const std::string shape = rng.pick(r.shapes);
    Vec2 size{static_cast<float>(rng.in(r.size.min, r.size.max)), 0};
    size.y = shape == "circle" ? size.x : static_cast<float>(rng.in(r.size.min, r.size.max));
    const double density = rng.in(r.density.min, r.density.max);
    Box b;
    if (!place(rng, size, spec.blocks.region_min, spec.blocks.region_max, margin, taken, &b))
      continue;
    std::string name = "random_body_" + std::to_string(k);
    while (std::any_of(spec.base.config.bodies.begin(), spec.base.config.bodies.end(),
                       [&](const BodyDef& d) { return d.name == name; }))
      name += "_";  // the template's names come first
    Json body = {{"name", name},
                 {"shape", shape},
                 {"density", density},
                 {"position", {0.5 * (b.lo.x + b.hi.x), 0.5 * (b.lo.y + b.hi.y)}}};
    if (shape == "circle")
      body["radius"] = 0.5 * size.x;
    else
      body["size"] = {size.x, size.y};
    bodies.push_back(body);
  }
  return bodies;
}

}  // namespace

DatasetSpec parse_dataset_spec(const std::string& json_text, const std::string& origin) {
  const Json doc = scene_impl::parse_json_document(json_text, origin);
  const scene_impl::JsonLocator locator(json_text);
  IssueLog log(origin, &locator);
  scene_impl::log_duplicate_keys(locator, origin, log);
  const std::string stem = std::filesystem::path(origin).stem().string();
  DatasetSpec spec = SpecReader(origin, locator, log).read(doc, stem.empty() ? origin : stem);
  if (!log.empty()) log.throw_all();
  spec.origin = origin;
  spec.text = json_text;
  return spec;
}

DatasetSpec load_dataset_spec(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) {
    SceneIssue issue;
    issue.origin = path;
    issue.message = "cannot read dataset spec: no such file, or not a readable file";
    throw SceneLoadError({issue});
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_dataset_spec(text.str(), path);
}

Scene trajectory_scene(const DatasetSpec& spec, Split split, int index) {
  Stream rng(stream_seed(spec.seed, split, index));
  Json scene = Json::parse(spec.scene_template);
  std::vector<Box> taken;
  for (const BodyDef& b : spec.base.config.bodies)
    taken.push_back(body_box(b));
  Json blocks = random_blocks(spec, rng, taken);
  Json bodies = random_bodies(spec, rng, taken);
  for (auto& b : blocks)
    scene["blocks"].push_back(b);
  for (auto& b : bodies)
    scene["bodies"].push_back(b);
  const std::string origin =
      spec.origin + " (" + split_name(split) + " trajectory " + std::to_string(index) + ")";
  IssueLog log(origin, nullptr);
  Scene out = scene_impl::read_scene(scene, spec.name, log);
  if (!log.empty()) log.throw_all();
  return out;
}

}  // namespace ooze
