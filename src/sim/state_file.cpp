// Binary save and load of a whole World.
//
// Layout: the 8-byte magic "OOZESTAT", a little-endian u32 format version, a
// u64 payload size, the payload, and a 64-bit FNV-1a checksum of the payload.
// One function, serialize(), lists every saved field for both directions, so
// the writer and the reader cannot drift apart.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <type_traits>

#include "ooze/material_parameters.hpp"
#include "ooze/memory_budget.hpp"
#include "world_state.hpp"

namespace ooze {

namespace {

constexpr char kMagic[8] = {'O', 'O', 'Z', 'E', 'S', 'T', 'A', 'T'};
// 2: rigid bodies; 3: springs stored once, by owner id; 4: the relaxation
// policy; 5: spring stiffness in m^2/s^2, mirror walls; 6: material
// parameters in their declared order; 11: the relaxation's attraction law;
// 12: the body boundary's model and cohesion.
constexpr uint32_t kVersion = World::kStateFileVersion;
constexpr uint64_t kMaxPayload = uint64_t{1} << 36;  // 64 GiB: anything larger is damage

uint64_t fnv1a(const std::string& data) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  static constexpr bool kReading = false;
  template <class T>
  void scalar(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void string(std::string& v) {
    uint64_t n = v.size();
    scalar(n);
    out_.append(v);
  }
  template <class T>
  void array(std::vector<T>& v) {
    uint64_t n = v.size();
    scalar(n);
    if (n) out_.append(reinterpret_cast<const char*>(v.data()), n * sizeof(T));
  }
  template <class T>
  void count(std::vector<T>& v) {
    uint64_t n = v.size();
    scalar(n);
  }
  std::string& data() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  static constexpr bool kReading = true;
  explicit Reader(const std::string& data) : data_(data) {}
  template <class T>
  void scalar(T& v) {
    need(sizeof v);
    std::memcpy(&v, data_.data() + at_, sizeof v);
    at_ += sizeof v;
  }
  void string(std::string& v) {
    uint64_t n = 0;
    scalar(n);
    need(n);
    v.assign(data_.data() + at_, n);
    at_ += n;
  }
  template <class T>
  void array(std::vector<T>& v) {
    uint64_t n = 0;
    scalar(n);
    if (n > (data_.size() - at_) / sizeof(T))
      throw StateFileError("damaged state file (array size)");
    v.resize(n);
    if (n) std::memcpy(v.data(), data_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  template <class T>
  void count(std::vector<T>& v) {
    uint64_t n = 0;
    scalar(n);
    if (n > 1u << 20) throw StateFileError("damaged state file (count)");
    v.resize(n);
  }
  bool at_end() const { return at_ == data_.size(); }

 private:
  void need(uint64_t n) const {
    if (n > data_.size() - at_) throw StateFileError("damaged state file (truncated payload)");
  }
  const std::string& data_;
  size_t at_ = 0;
};

// A bool as a byte: any other byte value read straight into a bool is undefined.
template <class A>
void serialize_flag(A& ar, bool& flag) {
  uint8_t byte = flag ? 1 : 0;
  ar.scalar(byte);
  if constexpr (A::kReading) {
    if (byte > 1) throw StateFileError("inconsistent state file: flag value");
    flag = byte != 0;
  }
}

// A count, then each element.
template <class A, class T>
void serialize_each(A& ar, std::vector<T>& v) {
  ar.count(v);
  for (T& element : v)
    serialize(ar, element);
}

template <class A, class T>
void optional_float(A& ar, std::optional<T>& v) {
  uint8_t has = v.has_value();
  ar.scalar(has);
  T value = v.value_or(T{});
  ar.scalar(value);
  if constexpr (A::kReading) v = has ? std::optional<T>(value) : std::nullopt;
}

// The material's number parameters in the order of their declaration
// (material_parameters.hpp): a parameter declared there is saved and loaded.
template <class A>
void serialize(A& ar, Material& m) {
  ar.string(m.name);
  ar.scalar(m.color);
  ar.scalar(m.springs);
  for (const MaterialParameter& p : material_parameters())
    ar.scalar(m.*p.member);
}

template <class A>
void serialize(A& ar, Obstacle& o) {
  ar.string(o.name);
  ar.scalar(o.shape);
  ar.scalar(o.center);
  ar.scalar(o.half_extents);
  ar.scalar(o.angle);
  ar.scalar(o.radius);
  ar.scalar(o.a);
  ar.scalar(o.b);
  ar.scalar(o.thickness);
  optional_float(ar, o.friction);
  optional_float(ar, o.stickiness);
}

template <class A>
void serialize(A& ar, Source& src) {
  ar.string(src.name);
  ar.scalar(src.position);
  ar.scalar(src.direction);
  ar.scalar(src.speed);
  ar.scalar(src.spread);
  ar.scalar(src.width);
  ar.scalar(src.rate);
  ar.scalar(src.material);
  ar.scalar(src.limit);
  ar.scalar(src.lifetime);
  ar.scalar(src.start_time);
  ar.scalar(src.stop_time);
}

template <class A>
void serialize(A& ar, Drain& d) {
  ar.string(d.name);
  ar.scalar(d.shape);
  ar.scalar(d.center);
  ar.scalar(d.half_extents);
  ar.scalar(d.radius);
}

template <class A>
void serialize(A& ar, BodyState& b) {
  BodyDef& d = b.def;
  ar.string(d.name);
  ar.scalar(d.shape);
  ar.scalar(d.half_extents);
  ar.scalar(d.radius);
  ar.array(d.vertices);
  ar.scalar(d.position);
  ar.scalar(d.angle);
  ar.scalar(d.linear_velocity);
  ar.scalar(d.angular_velocity);
  ar.scalar(d.density);
  ar.scalar(d.friction);
  ar.scalar(d.restitution);
  serialize_flag(ar, d.dynamic);
  optional_float(ar, d.particle_friction);
  optional_float(ar, d.stickiness);
  ar.scalar(b.position);
  ar.scalar(b.angle);
  ar.scalar(b.linear_velocity);
  ar.scalar(b.angular_velocity);
}

// Springs are saved in their canonical layout (Springs::Flat), not as they lie
// in memory: a saved state does not depend on the thread count.
template <class A>
void serialize(A& ar, detail::WorldState& s, detail::Springs::Flat& springs) {
  WorldSettings& set = s.settings;
  ar.scalar(set.width);
  ar.scalar(set.height);
  ar.scalar(set.gravity);
  ar.scalar(set.h);
  ar.scalar(set.spacing);
  ar.scalar(set.time_step);
  ar.scalar(set.substeps);
  ar.scalar(set.relaxation.iterations);
  serialize_flag(ar, set.relaxation.normalised);
  ar.scalar(set.relaxation.tolerance);
  serialize_flag(ar, set.relaxation.chebyshev);
  ar.scalar(set.relaxation.projection_cell);
  serialize_flag(ar, set.relaxation.pressure_masses);
  serialize_flag(ar, set.relaxation.cohesion_repulsion);
  bool pressure_attraction = set.relaxation.attraction == AttractionLaw::kPressure;
  serialize_flag(ar, pressure_attraction);
  if constexpr (A::kReading)
    set.relaxation.attraction =
        pressure_attraction ? AttractionLaw::kPressure : AttractionLaw::kPairs;
  bool ghost_boundary = set.relaxation.body_boundary == BodyBoundaryModel::kGhosts;
  serialize_flag(ar, ghost_boundary);
  if constexpr (A::kReading)
    set.relaxation.body_boundary =
        ghost_boundary ? BodyBoundaryModel::kGhosts : BodyBoundaryModel::kTable;
  ar.scalar(set.relaxation.body_cohesion);
  ar.scalar(set.particle_cap);
  ar.scalar(set.seed);
  ar.scalar(set.wall_friction);
  ar.scalar(set.wall_stickiness);
  serialize_flag(ar, set.mirror_walls);
  ar.scalar(set.blowup_speed);
  serialize_each(ar, s.materials);
  ar.array(s.cohesion);
  serialize_each(ar, s.obstacles);
  serialize_each(ar, s.sources);
  ar.array(s.source_state);
  serialize_each(ar, s.drains);
  serialize_each(ar, s.bodies);
  ar.scalar(s.next_id);
  ar.scalar(s.time);
  ar.scalar(s.steps);
  ar.scalar(s.last_substeps);
  ar.scalar(s.rng);
  serialize_flag(ar, s.cap_reported);
  detail::Particles& p = s.p;
  ar.array(p.x);
  ar.array(p.y);
  ar.array(p.vx);
  ar.array(p.vy);
  ar.array(p.px);
  ar.array(p.py);
  ar.array(p.material);
  ar.array(p.id);
  ar.array(p.life);
  ar.array(p.newborn);
  // Springs: per id its count, then all rows in id order.
  ar.array(springs.count);
  ar.array(springs.partner);
  ar.array(springs.rest);
}

// Everything a loaded state must satisfy before a World may use it.
void check_consistency(const detail::WorldState& s, const detail::Springs::Flat& sp) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw StateFileError(std::string("inconsistent state file: ") + what);
  };
  const size_t n = s.p.x.size();
  const detail::Particles& p = s.p;
  need(p.y.size() == n && p.vx.size() == n && p.vy.size() == n && p.px.size() == n &&
           p.py.size() == n && p.material.size() == n && p.id.size() == n && p.life.size() == n &&
           p.newborn.size() == n,
       "particle arrays differ in length");
  need(!s.materials.empty(), "no materials");
  need(s.settings.h > 0 && s.settings.spacing > 0 && s.settings.spacing < s.settings.h &&
           s.settings.h / s.settings.spacing <= kMaxSmoothingRatio && s.settings.time_step > 0 &&
           s.settings.width >= 2 * s.settings.h && s.settings.height >= 2 * s.settings.h,
       "bad settings");
  const WorldSettings& set = s.settings;
  need(std::isfinite(set.width) && std::isfinite(set.height) && std::isfinite(set.h) &&
           std::isfinite(set.time_step) && set.particle_cap > 0 &&
           set.particle_cap <= kMaxParticles && set.blowup_speed > 0 &&
           static_cast<double>(set.width) / set.h * (static_cast<double>(set.height) / set.h) <=
               kMaxDomainArea &&
           s.materials.size() <= static_cast<size_t>(kMaxMaterials),
       "bad settings");
  need(set.substeps.fixed >= 0 && set.substeps.fixed <= kMaxSubsteps && set.substeps.min >= 1 &&
           set.substeps.max >= set.substeps.min && set.substeps.max <= kMaxSubsteps &&
           set.substeps.cfl > 0 && std::isfinite(set.substeps.cfl),
       "bad substep policy");
  need(s.settings.relaxation.iterations >= 1 && s.settings.relaxation.iterations <= 64 &&
           s.settings.relaxation.tolerance >= 1 && std::isfinite(s.settings.relaxation.tolerance),
       "bad relaxation policy");
  need(s.cohesion.size() == s.materials.size() * s.materials.size(), "cohesion table size");
  need(s.source_state.size() == s.sources.size(), "source state count");
  for (size_t i = 0; i < n; ++i) {
    // A run keeps its particles inside the walls and stops at a NaN.
    need(p.x[i] >= 0 && p.x[i] <= set.width && p.y[i] >= 0 && p.y[i] <= set.height,
         "a particle outside the domain");
    need(std::isfinite(p.vx[i]) && std::isfinite(p.vy[i]) && std::isfinite(p.px[i]) &&
             std::isfinite(p.py[i]),
         "a particle's velocity or previous position is not finite");
    need(p.material[i] < s.materials.size(), "particle material out of range");
    need(p.id[i] < s.next_id, "particle id out of range");
  }
  for (const Source& src : s.sources) {
    need(src.material >= 0 && static_cast<size_t>(src.material) < s.materials.size(),
         "source material out of range");
    need(source_problem(src, set.width, set.height).empty(), "a source's numbers or its nozzle");
  }
  for (const Material& m : s.materials) {
    need(m.springs == SpringMode::kNone || m.springs == SpringMode::kElastic ||
             m.springs == SpringMode::kPlastic,
         "material spring mode");
    const std::string problem = material_problem(m);
    need(problem.empty(), ("material \"" + m.name + "\": " + problem).c_str());
  }
  for (const Obstacle& o : s.obstacles)
    need(o.shape == Obstacle::Shape::kBox || o.shape == Obstacle::Shape::kCircle ||
             o.shape == Obstacle::Shape::kSegment,
         "obstacle shape");
  for (const Drain& d : s.drains)
    need(d.shape == Drain::Shape::kBox || d.shape == Drain::Shape::kCircle, "drain shape");
  for (const BodyState& b : s.bodies) {
    need(b.def.shape == BodyDef::Shape::kBox || b.def.shape == BodyDef::Shape::kCircle ||
             b.def.shape == BodyDef::Shape::kPolygon,
         "body shape");
    need(b.def.density > 0 && b.def.half_extents.x > 0 && b.def.half_extents.y > 0 &&
             b.def.radius > 0 && b.def.vertices.size() <= 8,
         "body definition");
    need(b.def.shape != BodyDef::Shape::kPolygon || b.def.vertices.size() >= 3, "body polygon");
  }
  need(sp.count.size() <= s.next_id, "spring rows");
  uint64_t total = 0;
  for (uint32_t c : sp.count)
    total += c;
  need(total == sp.partner.size() && sp.rest.size() == sp.partner.size(), "spring arrays");
  // Ids are unique: the id-to-index map and every spring row rely on it.
  std::vector<uint32_t> ids(p.id);
  std::sort(ids.begin(), ids.end());
  need(std::adjacent_find(ids.begin(), ids.end()) == ids.end(), "two particles with one id");
  // A removed particle's row goes with it (its partners may still be gone:
  // the next spring pass drops those springs).
  uint64_t at = 0;
  for (uint32_t a = 0; a < sp.count.size(); ++a) {
    need(sp.count[a] == 0 || std::binary_search(ids.begin(), ids.end(), a),
         "springs of a particle that is gone");
    for (uint32_t k = 0; k < sp.count[a]; ++k, ++at) {
      const uint32_t partner = sp.partner[at];
      need(partner < s.next_id && partner > a, "spring partner id");
      need(std::isfinite(sp.rest[at]) && sp.rest[at] >= 0, "spring rest length");
    }
  }
}

// The header's payload size against what a seekable stream holds after the
// header (the payload and the checksum, nothing more), before anything is
// allocated: a damaged size must not become a huge allocation.
void check_payload_size(std::istream& in, uint64_t size) {
  const std::streampos here = in.tellg();
  if (here == std::streampos(-1)) return;  // not seekable: read_payload grows as data arrives
  in.seekg(0, std::ios::end);
  const std::streampos end = in.tellg();
  in.seekg(here);
  if (end == std::streampos(-1) || !in) return;
  const uint64_t held = static_cast<uint64_t>(end - here);
  if (held != size + sizeof(uint64_t))
    throw StateFileError("damaged state file (its header gives a payload of " +
                         std::to_string(size) + " bytes, the file holds " +
                         std::to_string(held < sizeof(uint64_t) ? 0 : held - sizeof(uint64_t)) +
                         ")");
}

// The payload, read in pieces so that memory grows only with the bytes that
// are really there.
std::string read_payload(std::istream& in, uint64_t size) {
  constexpr uint64_t kPiece = 1 << 20;
  std::string payload;
  while (payload.size() < size && in) {
    const size_t before = payload.size();
    const size_t piece = static_cast<size_t>(std::min<uint64_t>(kPiece, size - before));
    payload.resize(before + piece);
    in.read(payload.data() + before, static_cast<std::streamsize>(piece));
    payload.resize(before + static_cast<size_t>(in.gcount()));
  }
  if (payload.size() != size) throw StateFileError("damaged state file (truncated)");
  return payload;
}

}  // namespace

void World::save(std::ostream& out) const {
  Writer w;
  detail::WorldState& s = *state_;
  detail::extend_spring_rows(s, s.any_springs);  // rows for particles added since the last substep
  detail::Springs::Flat springs = s.springs.flatten();
  serialize(w, s, springs);
  const std::string& payload = w.data();
  const uint32_t version = kVersion;
  const uint64_t size = payload.size();
  const uint64_t checksum = fnv1a(payload);
  out.write(kMagic, sizeof kMagic);
  out.write(reinterpret_cast<const char*>(&version), sizeof version);
  out.write(reinterpret_cast<const char*>(&size), sizeof size);
  out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
  out.write(reinterpret_cast<const char*>(&checksum), sizeof checksum);
}

namespace {

// The world the file holds, held to the memory limit as a scene's is
// (memory_budget.hpp), before its grid, derived arrays and per-id arrays are
// allocated: the id arrays grow with the next id, which a file can set to
// four billion over a handful of particles.
void check_memory(const detail::WorldState& s) {
  WorldConfig c;
  c.settings = s.settings;
  c.materials = s.materials;
  c.sources = s.sources;
  for (const BodyState& b : s.bodies)
    c.bodies.push_back(b.def);  // their ghosts, if any
  MemoryNeed need = memory_need(c, static_cast<double>(s.n()), detail::material_indices_in_use(s));
  need.extra_ids = static_cast<double>(s.next_id) - static_cast<double>(s.n());
  const std::string problem = memory_problem(need);
  if (!problem.empty()) throw StateFileError("the saved world " + problem);
}

}  // namespace

World World::load(std::istream& in) {
  char magic[8] = {};
  in.read(magic, sizeof magic);
  if (in.gcount() != sizeof magic || std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw StateFileError("not an Ooze state file (bad magic)");
  uint32_t version = 0;
  uint64_t size = 0;
  in.read(reinterpret_cast<char*>(&version), sizeof version);
  in.read(reinterpret_cast<char*>(&size), sizeof size);
  if (!in) throw StateFileError("damaged state file (truncated header)");
  if (version != kVersion)
    throw StateFileError("state file format version " + std::to_string(version) +
                         ", this build reads version " + std::to_string(kVersion));
  if (size > kMaxPayload) throw StateFileError("damaged state file (payload size)");
  check_payload_size(in, size);
  const std::string payload = read_payload(in, size);
  uint64_t checksum = 0;
  in.read(reinterpret_cast<char*>(&checksum), sizeof checksum);
  if (!in) throw StateFileError("damaged state file (truncated)");
  if (in.peek() != std::char_traits<char>::eof())
    throw StateFileError("damaged state file (bytes after its end)");
  if (checksum != fnv1a(payload)) throw StateFileError("damaged state file (checksum mismatch)");

  World world;
  detail::WorldState& s = world.state();
  Reader r(payload);
  detail::Springs::Flat springs;
  serialize(r, s, springs);
  if (!r.at_end()) throw StateFileError("damaged state file (trailing bytes)");
  check_consistency(s, springs);
  check_memory(s);
  s.springs.assign(springs);
  detail::rebuild_derived(s);
  detail::extend_spring_rows(s, s.any_springs);
  detail::rebuild_id_index(s);
  world.set_threads(0);
  return world;
}

}  // namespace ooze
