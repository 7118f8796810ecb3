// The scene schema, key by key. Reading is deliberately tolerant of its own
// failures: a bad value is recorded and skipped (or replaced by a default) so
// that everything after it is still checked, and cross-checks (spacing < h,
// blocks inside the domain, the particle cap) run only when the values they
// depend on were valid, so one mistake does not cascade into several messages.
#include "scene_schema.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "block_lattice.hpp"
#include "body_geometry.hpp"
#include "ooze/memory_budget.hpp"
#include "ooze/portable_math.hpp"
#include "suggest.hpp"

namespace ooze::scene_impl {

namespace {

const std::vector<std::string> kTopKeys = {
    "name",   "description", "domain",       "gravity",   "time_step",    "substeps",  "relaxation",
    "h",      "spacing",     "particle_cap", "seed",      "blowup_speed", "materials", "cohesion",
    "blocks", "sources",     "drains",       "obstacles", "bodies"};

}  // namespace

Range scene_range(ParameterRange range) {
  switch (range) {
    case ParameterRange::kPositive:
      return Range::positive();
    case ParameterRange::kUnit:
      return Range::unit();
    case ParameterRange::kNonNegative:
    case ParameterRange::kZeroOrAboveOne:
      break;
  }
  return Range::non_negative();
}

namespace {

std::vector<std::string> material_keys() {
  std::vector<std::string> keys = {"name", "base", "color", "springs"};
  for (const MaterialParameter& p : material_parameters())
    keys.push_back(p.key);
  return keys;
}

// A short number for geometric messages: 4 significant digits.
std::string short_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

std::string count_text(double count) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.0f", count);
  return buffer;
}

// One shape of a block, drain or obstacle and the keys only it uses.
struct ShapeKeys {
  std::string shape;
  std::vector<std::string> keys;
};

Point point(Vec2 v) {
  return {v.x, v.y};
}

class SceneReader {
 public:
  explicit SceneReader(IssueLog& log) : log_(log), values_(log) {}

  Scene read(const Json& doc, const std::string& default_name) {
    scene_.name = default_name;
    scene_.config.materials = builtin_materials();
    for (std::size_t i = 0; i < scene_.config.materials.size(); ++i)
      register_material(scene_.config.materials[i].name, static_cast<int>(i));

    ObjectReader top(values_, doc, "", kTopKeys);
    if (!top.ok()) return std::move(scene_);
    if (auto name = top.string("name")) {
      if (name->empty())
        log_.at_value("name", "must not be empty");
      else
        scene_.name = *name;
    }
    if (auto description = top.string("description")) scene_.description = *description;
    read_domain(top);
    read_settings(top);
    read_materials(top.get("materials"));
    read_cohesion(top.get("cohesion"));
    read_blocks(top.get("blocks"));
    read_sources(top.get("sources"));
    read_drains(top.get("drains"));
    read_obstacles(top.get("obstacles"));
    read_bodies(top.get("bodies"));
    top.finish();

    scene_.used_materials.assign(used_.begin(), used_.end());
    if (log_.empty()) check_memory();
    if (log_.empty()) fill_particles();
    return std::move(scene_);
  }

 private:
  WorldSettings& settings() { return scene_.config.settings; }

  // ---- domain and settings ---------------------------------------------

  void read_domain(ObjectReader& top) {
    const Json* v = top.require("domain");
    if (!v) return;
    ObjectReader d(values_, *v, "domain",
                   {"width", "height", "friction", "stickiness", "mirror_walls"});
    const auto width = d.required_number("width", Range::positive());
    const auto height = d.required_number("height", Range::positive());
    if (width) settings().width = static_cast<float>(*width);
    if (height) settings().height = static_cast<float>(*height);
    if (width && height) {
      domain_ok_ = true;
      width_ = *width;
      height_ = *height;
    }
    if (auto f = d.number("friction", Range::unit()))
      settings().wall_friction = static_cast<float>(*f);
    if (auto s = d.number("stickiness", Range::non_negative()))
      settings().wall_stickiness = static_cast<float>(*s);
    if (auto m = d.boolean("mirror_walls")) settings().mirror_walls = *m;
    d.finish();
  }

  void read_settings(ObjectReader& top) {
    if (auto g = top.vec2("gravity")) settings().gravity = *g;
    if (auto dt = top.number("time_step", Range::positive()))
      settings().time_step = static_cast<float>(*dt);
    if (const Json* v = top.get("substeps")) read_substeps(*v);
    if (const Json* v = top.get("relaxation")) read_relaxation(*v);

    // Whichever of h and spacing a scene leaves out follows the other at the
    // solver's default ratio, so one key changes the resolution.
    // WorldSettings' default spacing, as a double: the lattice is filled in doubles.
    spacing_ = 0.02;
    double h = kDefaultSmoothingRatio * spacing_;
    bool h_ok = true;
    if (top.get("h")) {
      const auto value = top.number("h", Range::positive());
      h_ok = value.has_value();
      if (value) h = *value;
      spacing_ = h / kDefaultSmoothingRatio;
    } else if (top.get("spacing")) {
      if (const auto s = top.number("spacing", Range::positive())) h = kDefaultSmoothingRatio * *s;
    }
    settings().h = static_cast<float>(h);
    spacing_ok_ = h_ok;
    if (top.get("spacing")) {
      const auto s = top.number("spacing", Range::positive());
      if (s && h_ok && !(*s < h)) {
        log_.at_value("spacing",
                      "must be < h (" + format_number(h) + "), got " + format_number(*s));
        spacing_ok_ = false;
      } else if (s && h_ok && h / *s > kMaxSmoothingRatio) {
        log_.at_value("spacing", "must be at least h / " + format_number(kMaxSmoothingRatio) +
                                     " (" + format_number(h / kMaxSmoothingRatio) + "), got " +
                                     format_number(*s));
        spacing_ok_ = false;
      } else if (s) {
        spacing_ = *s;
      } else {
        spacing_ok_ = false;
      }
    }
    settings().spacing = static_cast<float>(spacing_);

    check_domain_against_h(h);
    if (top.get("particle_cap")) {
      const auto cap =
          top.integer("particle_cap", Range{Range::Bound::kClosed, 1, Range::Bound::kClosed,
                                            static_cast<double>(kMaxParticles)});
      if (cap) settings().particle_cap = *cap;
      cap_ok_ = cap.has_value();
    }
    if (const Json* v = top.get("seed")) {
      if (auto seed = values_.unsigned_integer(*v, "seed")) settings().seed = *seed;
    }
    if (auto b = top.number("blowup_speed", Range::positive()))
      settings().blowup_speed = static_cast<float>(*b);
  }

  // The domain must hold a neighbourhood (2 h) and fit the neighbour grid
  // (kMaxDomainArea), as the World requires.
  void check_domain_against_h(double h) {
    if (!domain_ok_ || !spacing_ok_) return;
    if (width_ < 2 * h || height_ < 2 * h)
      log_.at_value("h", "must be at most half the domain's smaller side (" +
                             format_number(std::min(width_, height_) / 2) + "), got " +
                             format_number(h));
    else if (width_ / h * (height_ / h) > kMaxDomainArea)
      log_.at_value("domain", "is too large for h = " + format_number(h) +
                                  ": (width / h) (height / h) is " +
                                  format_number(width_ / h * (height_ / h)) + ", at most " +
                                  format_number(kMaxDomainArea));
  }

  void read_relaxation(const Json& v) {
    RelaxationPolicy& policy = settings().relaxation;
    ObjectReader o(
        values_, v, "relaxation",
        {"iterations", "normalised", "tolerance", "chebyshev", "projection_cell", "pressure_masses",
         "cohesion_repulsion", "attraction", "body_boundary", "body_cohesion"});
    if (auto n =
            o.integer("iterations", Range{Range::Bound::kClosed, 1, Range::Bound::kClosed, 64}))
      policy.iterations = static_cast<int>(*n);
    if (auto b = o.boolean("normalised")) policy.normalised = *b;
    if (auto t = o.number("tolerance", Range::at_least(1)))
      policy.tolerance = static_cast<float>(*t);
    if (auto b = o.boolean("chebyshev")) policy.chebyshev = *b;
    if (auto b = o.boolean("pressure_masses")) policy.pressure_masses = *b;
    if (auto b = o.boolean("cohesion_repulsion")) policy.cohesion_repulsion = *b;
    if (auto law = o.choice("attraction", {"pairs", "pressure"}))
      policy.attraction = *law == "pressure" ? AttractionLaw::kPressure : AttractionLaw::kPairs;
    if (auto model = o.choice("body_boundary", {"table", "ghosts"})) {
      policy.body_boundary =
          *model == "ghosts" ? BodyBoundaryModel::kGhosts : BodyBoundaryModel::kTable;
      if (policy.body_boundary == BodyBoundaryModel::kGhosts && policy.iterations != 1)
        log_.at_value("relaxation.body_boundary", "\"ghosts\" needs relaxation.iterations 1, got " +
                                                      std::to_string(policy.iterations));
    }
    if (auto c = o.number("body_cohesion", Range::unit()))
      policy.body_cohesion = static_cast<float>(*c);
    if (auto c = o.number("projection_cell", Range::at_least(0))) {
      if (*c > 0 && *c < kMinProjectionCell)
        log_.at_value("relaxation.projection_cell",
                      "must be 0 (off) or at least 1 (cells narrower than h hold too few "
                      "particles for an even fill), got " +
                          format_number(*c));
      else
        policy.projection_cell = static_cast<float>(*c);
    }
    o.finish();
  }

  void read_substeps(const Json& v) {
    SubstepPolicy& policy = settings().substeps;
    const std::string what =
        "must be \"auto\", an integer >= 1 or an object {\"min\", \"max\", \"cfl\"}, got ";
    if (v.is_string()) {
      if (v.get<std::string>() != "auto")
        log_.at_value("substeps",
                      what + describe_value(v) + did_you_mean(v.get<std::string>(), {"auto"}));
    } else if (v.is_number()) {
      if (auto n = values_.integer(v, "substeps", Range::at_least(1))) {
        if (*n > kMaxSubsteps)
          log_.at_value("substeps", "must be at most " + std::to_string(kMaxSubsteps) + ", got " +
                                        describe_value(v));
        else
          policy.fixed = static_cast<int>(*n);
      }
    } else if (v.is_object()) {
      ObjectReader o(values_, v, "substeps", {"min", "max", "cfl"});
      const auto count = [&](const char* key) -> std::optional<int64_t> {
        const auto n = o.integer(key, Range::at_least(1));
        if (n && *n > kMaxSubsteps) {
          log_.at_value(o.path(key), "must be at most " + std::to_string(kMaxSubsteps) + ", got " +
                                         std::to_string(*n));
          return std::nullopt;
        }
        return n;
      };
      const auto min = count("min");
      const auto max = count("max");
      if (min) policy.min = static_cast<int>(*min);
      if (max) policy.max = static_cast<int>(*max);
      if ((min || !o.get("min")) && (max || !o.get("max")) && policy.max < policy.min)
        log_.at_value(o.get("max") ? "substeps.max" : "substeps.min",
                      o.get("max") ? "must be >= min (" + std::to_string(policy.min) + "), got " +
                                         std::to_string(policy.max)
                                   : "must be <= max (" + std::to_string(policy.max) + "), got " +
                                         std::to_string(policy.min));
      if (auto cfl = o.number("cfl", Range::positive())) policy.cfl = static_cast<float>(*cfl);
      o.finish();
    } else {
      log_.at_value("substeps", what + describe_value(v));
    }
  }

  // ---- materials ---------------------------------------------------------

  void register_material(const std::string& name, int index) {
    material_index_[name] = index;
    material_names_.push_back(name);
  }

  // The index of the material named by v; used marks it as used by the scene.
  std::optional<int> material_ref(const Json& v, const std::string& path, bool used) {
    const auto name = values_.string(v, path);
    if (!name) return std::nullopt;
    const auto it = material_index_.find(*name);
    if (it == material_index_.end()) {
      log_.at_value(path,
                    "unknown material \"" + *name + "\"" + did_you_mean(*name, material_names_));
      return std::nullopt;
    }
    if (used) used_.insert(it->second);
    return it->second;
  }

  void read_material_fields(ObjectReader& o, Material& m) {
    const Range unit = Range::unit();
    if (const Json* v = o.get("color")) {
      if (auto c = values_.numbers(*v, o.path("color"), 3, "[r, g, b]", unit))
        m.color = {static_cast<float>((*c)[0]), static_cast<float>((*c)[1]),
                   static_cast<float>((*c)[2])};
    }
    for (const MaterialParameter& p : material_parameters()) {
      const auto x = o.number(p.key, scene_range(p.range));
      if (!x) continue;
      // Checked as the float the World will hold and check again (1e-50 > 0
      // as a double, 0 as a float), so that check and run agree.
      const float value = static_cast<float>(*x);
      if (in_range(p.range, value))
        m.*p.member = value;
      else
        log_.at_value(o.path(p.key), range_requirement(p.range) + ", got " + format_number(*x));
    }
    if (auto springs = o.choice("springs", {"none", "elastic", "plastic"}))
      m.springs = *springs == "none"      ? SpringMode::kNone
                  : *springs == "elastic" ? SpringMode::kElastic
                                          : SpringMode::kPlastic;
  }

  void read_materials(const Json* v) {
    if (!v || !values_.expect_array(*v, "materials")) return;
    const std::size_t builtin_count = scene_.config.materials.size();
    if (builtin_count + v->size() > static_cast<std::size_t>(kMaxMaterials)) {
      log_.at_value("materials", "lists " + std::to_string(v->size()) + " materials; with the " +
                                     std::to_string(builtin_count) + " built-in ones at most " +
                                     std::to_string(kMaxMaterials) + " are allowed");
      return;
    }
    struct Entry {
      const Json* json;
      std::string path;
      int index = -1;  // -1: not a material (no name, duplicate): checked only
      bool builtin = false;
    };
    std::vector<Entry> entries;
    std::map<std::string, std::string> listed_at;  // name -> path of its entry

    // Pass 1: names, so that every material exists (and can be referred to)
    // whatever order the entries come in and whatever errors they contain.
    for (std::size_t i = 0; i < v->size(); ++i) {
      Entry e{&(*v)[i], element_path("materials", i)};
      if (!values_.expect_object(*e.json, e.path)) continue;
      const auto name_it = e.json->find("name");
      std::optional<std::string> name;
      if (name_it == e.json->end())
        log_.at_value(e.path, "missing required key \"name\"");
      else
        name = values_.string(*name_it, member_path(e.path, "name"));
      if (name && name->empty()) {
        log_.at_value(member_path(e.path, "name"), "must not be empty");
        name.reset();
      }
      if (name) {
        const auto seen = listed_at.find(*name);
        if (seen != listed_at.end()) {
          log_.at_value(member_path(e.path, "name"),
                        "duplicate material name \"" + *name + "\" (also " + seen->second + ")");
        } else {
          listed_at[*name] = e.path;
          if (const auto it = material_index_.find(*name);
              it != material_index_.end() && static_cast<std::size_t>(it->second) < builtin_count) {
            e.index = it->second;
            e.builtin = true;
          } else {
            Material placeholder = builtin_materials()[0];
            placeholder.name = *name;
            e.index = static_cast<int>(scene_.config.materials.size());
            scene_.config.materials.push_back(placeholder);
            register_material(*name, e.index);
          }
          used_.insert(e.index);
        }
      }
      entries.push_back(e);
    }

    // Pass 2: overrides of built-ins, so that a new material based on one
    // inherits the scene's version of it whatever the listing order.
    for (const Entry& e : entries) {
      if (!e.builtin) continue;
      ObjectReader o(values_, *e.json, e.path, material_keys());
      if (o.get("base"))
        log_.at_key(o.path("base"), "\"base\" cannot be used on built-in material \"" +
                                        scene_.config.materials[e.index].name +
                                        "\" (its entry overrides the built-in's fields)");
      read_material_fields(o, scene_.config.materials[e.index]);
      o.finish();
    }

    // Pass 3: new materials, in order, from their base.
    for (const Entry& e : entries) {
      if (e.builtin) continue;
      ObjectReader o(values_, *e.json, e.path, material_keys());
      Material m = builtin_materials()[0];
      if (const Json* b = o.get("base"); b && e.index < 0) {
        values_.string(*b, o.path("base"));  // not a material: only checked
      } else if (b) {
        if (auto base = values_.string(*b, o.path("base"))) {
          const auto it = material_index_.find(*base);
          if (it == material_index_.end()) {
            log_.at_value(o.path("base"), "unknown material \"" + *base + "\"" +
                                              did_you_mean(*base, material_names_));
          } else if (static_cast<std::size_t>(it->second) >= builtin_count &&
                     it->second >= e.index) {
            log_.at_value(
                o.path("base"),
                "material \"" + *base + "\" must be a built-in or listed earlier to be a base");
          } else {
            m = scene_.config.materials[it->second];
          }
        }
      } else {
        m = scene_.config.materials[0];  // the scene's water
      }
      if (e.index >= 0) m.name = scene_.config.materials[e.index].name;
      read_material_fields(o, m);
      o.finish();
      if (e.index >= 0) scene_.config.materials[e.index] = m;
    }
  }

  void read_cohesion(const Json* v) {
    if (!v || !values_.expect_array(*v, "cohesion")) return;
    std::map<std::pair<int, int>, std::string> seen;
    for (std::size_t i = 0; i < v->size(); ++i) {
      const std::string path = element_path("cohesion", i);
      ObjectReader o(values_, (*v)[i], path, {"materials", "value"});
      if (!o.ok()) continue;
      std::optional<int> a, b;
      if (const Json* m = o.require("materials")) {
        const std::string mp = o.path("materials");
        if (!m->is_array() || m->size() != 2) {
          log_.at_value(mp, "must be an array of 2 material names [a, b], got " +
                                (m->is_array() ? std::to_string(m->size()) +
                                                     (m->size() == 1 ? " element" : " elements")
                                               : describe_value(*m)));
        } else {
          a = material_ref((*m)[0], element_path(mp, 0), false);
          b = material_ref((*m)[1], element_path(mp, 1), false);
        }
      }
      const auto value = o.required_number("value", Range::unit());
      o.finish();
      if (!a || !b) continue;
      const std::string& name_a = scene_.config.materials[*a].name;
      if (*a == *b) {
        log_.at_value(o.path("materials"),
                      "a material cannot have cohesion with itself (\"" + name_a + "\")");
        continue;
      }
      const auto key = std::minmax(*a, *b);
      if (const auto it = seen.find(key); it != seen.end()) {
        log_.at_value(o.path("materials"), "cohesion between \"" + name_a + "\" and \"" +
                                               scene_.config.materials[*b].name +
                                               "\" is already given by " + it->second);
        continue;
      }
      seen[key] = path;
      if (value) scene_.config.cohesion.push_back({*a, *b, static_cast<float>(*value)});
    }
  }

  // ---- shapes ------------------------------------------------------------

  // Reads "shape" and widens o's allowed keys to that shape's; returns the
  // shape, or "" when missing or invalid.
  std::string read_shape(ObjectReader& o, const std::vector<ShapeKeys>& shapes,
                         const std::string& what) {
    std::vector<std::string> names;
    for (const ShapeKeys& s : shapes)
      names.push_back(s.shape);
    std::optional<std::string> shape;
    if (const Json* v = o.require("shape")) shape = values_.choice(*v, o.path("shape"), names);
    std::vector<std::string> own, others;
    for (const ShapeKeys& s : shapes)
      for (const std::string& k : s.keys)
        (shape && s.shape == *shape ? own : others).push_back(k);
    if (!shape) {
      o.allow(others);  // unknown shape: only keys no shape uses are reported
      return "";
    }
    o.allow(own);
    others.erase(std::remove_if(others.begin(), others.end(),
                                [&](const std::string& k) {
                                  return std::find(own.begin(), own.end(), k) != own.end();
                                }),
                 others.end());
    o.set_inapplicable(others, "a " + *shape + " " + what);
    return *shape;
  }

  std::string domain_text() const {
    return "the domain [0, " + short_number(width_) + "] x [0, " + short_number(height_) + "]";
  }

  // Inside [0, width] x [0, height], boundary included, within rounding: a
  // point the solver (in 32-bit floats) has on the boundary is inside too, as
  // the positions a saved scene (save_scene) holds are.
  bool inside_domain(Point p) const {
    const double tx = 1e-9 * std::max(1.0, width_), ty = 1e-9 * std::max(1.0, height_);
    const double w = std::max(width_, static_cast<double>(static_cast<float>(width_)));
    const double h = std::max(height_, static_cast<double>(static_cast<float>(height_)));
    return p.x >= -tx && p.y >= -ty && p.x <= w + tx && p.y <= h + ty;
  }

  // ---- blocks ------------------------------------------------------------

  struct Block {
    std::string path;
    Lattice lattice;  // a "points" block: count only, no rows
    int material = 0;
    Vec2 velocity;
    // A "points" block: one particle per position, with its own velocity when
    // velocities is not empty (else the block's velocity).
    std::vector<Vec2> positions, velocities;
  };

  void read_blocks(const Json* v) {
    if (!v || !values_.expect_array(*v, "blocks")) return;
    static const std::vector<ShapeKeys> shapes = {{"rectangle", {"min", "max"}},
                                                  {"circle", {"center", "radius"}},
                                                  {"polygon", {"vertices"}},
                                                  {"points", {"positions", "velocities"}}};
    double total = 0;
    bool any_estimate = false;
    for (std::size_t i = 0; i < v->size(); ++i) {
      const std::string path = element_path("blocks", i);
      ObjectReader o(values_, (*v)[i], path, {"shape", "material", "velocity"});
      if (!o.ok()) continue;
      const std::string shape = read_shape(o, shapes, "block");
      std::optional<int> material;
      if (const Json* m = o.require("material"))
        material = material_ref(*m, o.path("material"), true);
      Block block;
      block.path = path;
      if (auto vel = o.vec2("velocity")) block.velocity = *vel;
      std::optional<Lattice> lattice;
      if (shape == "rectangle") {
        const auto min = o.required_vec2("min"), max = o.required_vec2("max");
        if (min && max) {
          if (!(max->x > min->x) || !(max->y > min->y))
            log_.at_value(o.path("max"), "must be greater than min in both axes, got [" +
                                             short_number(max->x) + ", " + short_number(max->y) +
                                             "] with min [" + short_number(min->x) + ", " +
                                             short_number(min->y) + "]");
          else if (spacing_ok_)
            lattice = rectangle_lattice(point(*min), point(*max), spacing_, budget());
        }
      } else if (shape == "circle") {
        const auto center = o.required_vec2("center");
        const auto radius = o.required_number("radius", Range::positive());
        if (center && radius && spacing_ok_)
          lattice = circle_lattice(point(*center), *radius, spacing_, budget());
      } else if (shape == "polygon") {
        if (auto vertices = read_vertices(o, kMaxBlockVertices, polygon_problem)) {
          if (spacing_ok_) lattice = polygon_lattice(*vertices, spacing_, budget());
        }
      } else if (shape == "points") {
        if (read_points(o, block)) {
          lattice = Lattice{};
          lattice->count = static_cast<double>(block.positions.size());
        }
      }
      o.finish();
      if (!lattice) continue;
      if (shape == "points") {  // checked point by point, nothing to fill
        total += lattice->count;
        if (material) {
          block.material = *material;
          block.lattice = std::move(*lattice);
          blocks_.push_back(std::move(block));
        }
        continue;
      }
      if (lattice->count == 0) {
        log_.at_value(path, "contains no particles at spacing " + format_number(spacing_));
        continue;
      }
      total += lattice->count;
      any_estimate = any_estimate || !lattice->exact;
      if (lattice->enumerated && domain_ok_ &&
          (!inside_domain(lattice->min) || !inside_domain(lattice->max)))
        log_.at_value(path, "lies outside " + domain_text() + ": its particles span [" +
                                short_number(lattice->min.x) + ", " + short_number(lattice->max.x) +
                                "] x [" + short_number(lattice->min.y) + ", " +
                                short_number(lattice->max.y) + "]");
      if (material) {
        block.material = *material;
        block.lattice = std::move(*lattice);
        blocks_.push_back(std::move(block));
      }
    }
    block_particles_ = total;
    // Checked before a single particle is allocated (fill_particles).
    if (cap_ok_ && total > static_cast<double>(settings().particle_cap)) {
      log_.at_value("blocks", "the blocks make " + std::string(any_estimate ? "about " : "") +
                                  count_text(total) + " particles, more than particle_cap " +
                                  std::to_string(settings().particle_cap));
    } else if (cap_ok_) {
      for (const Block& b : blocks_)
        if (!b.lattice.enumerated)
          log_.at_value(b.path, "is too large to fill at spacing " + format_number(spacing_));
    }
  }

  // The world's memory, estimated as the World will (memory_budget.hpp), before
  // a particle is allocated, and reported at the key that needs the most.
  void check_memory() {
    const MemoryNeed need = memory_need(scene_.config, block_particles_, scene_.used_materials);
    const std::string problem = memory_problem(need);
    if (!problem.empty()) log_.at_value(memory_key(need), "the scene " + problem);
  }

  // The "positions" and "velocities" of a points block, into block. Each
  // point is checked (an [x, y] inside the domain) and named by its index;
  // returns false when any is bad.
  bool read_points(ObjectReader& o, Block& block) {
    const Json* positions = o.require("positions");
    const Json* velocities = o.get("velocities");
    const std::string ppath = o.path("positions"), vpath = o.path("velocities");
    if (velocities && o.get("velocity"))
      log_.at_key(o.path("velocity"),
                  "key \"velocity\" cannot be combined with \"velocities\" (a points block "
                  "gives either one velocity for every point or one per point)");
    bool ok = positions != nullptr;
    if (positions && !positions->is_array()) {
      log_.at_value(ppath, "must be an array of [x, y] points, got " + describe_value(*positions));
      ok = false;
    } else if (positions && positions->empty()) {
      log_.at_value(ppath, "must contain at least one point, got an empty array");
      ok = false;
    }
    if (velocities && !velocities->is_array()) {
      log_.at_value(vpath,
                    "must be an array of [vx, vy] velocities, got " + describe_value(*velocities));
      ok = false;
    } else if (velocities && positions && positions->is_array() &&
               velocities->size() != positions->size()) {
      log_.at_value(vpath, "must have one velocity per position (" +
                               std::to_string(positions->size()) + "), got " +
                               std::to_string(velocities->size()));
      ok = false;
    }
    // Out-of-domain points are listed up to this many, then counted.
    constexpr std::size_t kListed = 10;
    std::size_t outside = 0;
    if (positions && positions->is_array()) {
      block.positions.reserve(positions->size());
      for (std::size_t i = 0; i < positions->size(); ++i) {
        const std::string path = element_path(ppath, i);
        const auto p = values_.vec2((*positions)[i], path);
        if (!p) {
          ok = false;
          continue;
        }
        if (domain_ok_ && !inside_domain(point(*p))) {
          if (++outside <= kListed)
            log_.at_value(path, "lies outside " + domain_text() + ", got [" + short_number(p->x) +
                                    ", " + short_number(p->y) + "]");
          ok = false;
        }
        block.positions.push_back(*p);
      }
    }
    if (outside > kListed)
      log_.at_value(ppath, std::to_string(outside) + " points lie outside " + domain_text() +
                               " (the first " + std::to_string(kListed) + " are listed)");
    if (velocities && velocities->is_array()) {
      block.velocities.reserve(velocities->size());
      for (std::size_t i = 0; i < velocities->size(); ++i) {
        const auto v = values_.vec2((*velocities)[i], element_path(vpath, i));
        if (v)
          block.velocities.push_back(*v);
        else
          ok = false;
      }
    }
    return ok;
  }

  // Blocks beyond this are counted but not listed: the cap refuses them anyway.
  double budget() const {
    return static_cast<double>(cap_ok_ ? scene_.config.settings.particle_cap
                                       : WorldSettings{}.particle_cap);
  }

  // The "vertices" of a polygon, at most max_count of them, checked by
  // problem_of (which returns "" for a good polygon).
  std::optional<std::vector<Point>> read_vertices(
      ObjectReader& o, std::size_t max_count,
      std::string (*problem_of)(const std::vector<Point>&)) {
    const Json* v = o.require("vertices");
    if (!v) return std::nullopt;
    const std::string path = o.path("vertices");
    if (!v->is_array()) {
      log_.at_value(path, "must be an array of [x, y] points, got " + describe_value(*v));
      return std::nullopt;
    }
    if (v->size() < 3) {
      log_.at_value(path, "a polygon needs at least 3 vertices, got " + std::to_string(v->size()));
      return std::nullopt;
    }
    if (v->size() > max_count) {
      log_.at_value(path, std::string(max_count == kMaxBodyVertices ? "a body" : "a") +
                              " polygon has at most " + std::to_string(max_count) +
                              " vertices, got " + std::to_string(v->size()));
      return std::nullopt;
    }
    std::vector<Point> points;
    bool ok = true;
    for (std::size_t i = 0; i < v->size(); ++i) {
      const auto p = values_.vec2((*v)[i], element_path(path, i));
      if (p) points.push_back(point(*p));
      ok = ok && p.has_value();
    }
    if (!ok) return std::nullopt;
    const std::string problem = problem_of(points);
    if (!problem.empty()) {
      log_.at_value(path, problem);
      return std::nullopt;
    }
    return points;
  }

  void fill_particles() {
    std::size_t total = 0;
    for (const Block& b : blocks_)
      total += static_cast<std::size_t>(b.lattice.count);
    auto& particles = scene_.config.particles;
    particles.reserve(total);
    for (const Block& b : blocks_) {
      for (std::size_t k = 0; k < b.positions.size(); ++k) {
        ParticleInit p;
        p.position = b.positions[k];
        p.velocity = b.velocities.empty() ? b.velocity : b.velocities[k];
        p.material = b.material;
        particles.push_back(p);
      }
      for (const LatticeRow& row : b.lattice.rows)
        for (int64_t k = 0; k < row.count; ++k) {
          ParticleInit p;
          p.position = {static_cast<float>(row.x0 + static_cast<double>(k) * spacing_),
                        static_cast<float>(row.y)};
          p.velocity = b.velocity;
          p.material = b.material;
          particles.push_back(p);
        }
    }
  }

  // ---- sources, drains, obstacles ---------------------------------------

  void read_sources(const Json* v) {
    if (!v || !values_.expect_array(*v, "sources")) return;
    for (std::size_t i = 0; i < v->size(); ++i) {
      const std::string path = element_path("sources", i);
      ObjectReader o(values_, (*v)[i], path,
                     {"name", "material", "position", "direction", "speed", "spread", "width",
                      "rate", "limit", "lifetime", "start", "stop"});
      if (!o.ok()) continue;
      Source s;
      if (auto name = o.string("name")) s.name = *name;
      if (const Json* m = o.require("material")) {
        if (auto index = material_ref(*m, o.path("material"), true)) s.material = *index;
      }
      bool position_ok = false;
      if (auto p = o.required_vec2("position")) {
        s.position = *p;
        position_ok = domain_ok_ && inside_domain(point(*p));
        if (domain_ok_ && !position_ok)
          log_.at_value(o.path("position"), "lies outside " + domain_text() + ", got [" +
                                                short_number(p->x) + ", " + short_number(p->y) +
                                                "]");
      }
      if (auto d = o.vec2("direction")) {
        if (d->x == 0 && d->y == 0)
          log_.at_value(o.path("direction"), "must not be zero, got [0, 0]");
        else
          s.direction = *d;
      }
      if (auto x = o.number("speed", Range::non_negative())) s.speed = static_cast<float>(*x);
      if (auto x = o.number("spread", Range::non_negative())) s.spread = static_cast<float>(*x);
      const auto width = o.number("width", Range::positive());
      if (width) s.width = static_cast<float>(*width);
      if (auto x = o.number("rate", Range::positive())) s.rate = static_cast<float>(*x);
      if (auto x = o.integer("limit", Range::non_negative())) s.limit = *x;
      if (auto x = o.number("lifetime", Range::non_negative())) s.lifetime = static_cast<float>(*x);
      const auto start = o.number("start", Range::non_negative());
      if (start) s.start_time = static_cast<float>(*start);
      if (auto stop = o.number("stop", Range::non_negative())) {
        const bool start_ok = start || !o.get("start");
        if (*stop != 0 && start_ok && !(*stop > s.start_time))
          log_.at_value(o.path("stop"), "must be > start (" + format_number(start ? *start : 0) +
                                            ") or 0 for never, got " + format_number(*stop));
        else
          s.stop_time = static_cast<float>(*stop);
      }
      // The nozzle across the direction, as the World will check it.
      if (position_ok && (width || !o.get("width"))) {
        const std::string problem =
            source_problem(s, static_cast<float>(width_), static_cast<float>(height_));
        if (!problem.empty()) log_.at_value(o.path(o.get("width") ? "width" : "position"), problem);
      }
      o.finish();
      scene_.config.sources.push_back(s);
    }
  }

  void read_drains(const Json* v) {
    if (!v || !values_.expect_array(*v, "drains")) return;
    static const std::vector<ShapeKeys> shapes = {{"box", {"size"}}, {"circle", {"radius"}}};
    for (std::size_t i = 0; i < v->size(); ++i) {
      ObjectReader o(values_, (*v)[i], element_path("drains", i), {"name", "shape", "center"});
      if (!o.ok()) continue;
      Drain d;
      if (auto name = o.string("name")) d.name = *name;
      const std::string shape = read_shape(o, shapes, "drain");
      if (auto c = o.required_vec2("center")) d.center = *c;
      if (shape == "box") {
        d.shape = Drain::Shape::kBox;
        if (auto size = read_size(o)) d.half_extents = *size * 0.5f;
      } else if (shape == "circle") {
        d.shape = Drain::Shape::kCircle;
        if (auto r = o.required_number("radius", Range::positive()))
          d.radius = static_cast<float>(*r);
      }
      o.finish();
      scene_.config.drains.push_back(d);
    }
  }

  // "size": [width, height], each > 0 and, for a body, at least min_side.
  std::optional<Vec2> read_size(ObjectReader& o, double min_side = 0) {
    const Json* v = o.require("size");
    if (!v) return std::nullopt;
    const auto wh = values_.numbers(*v, o.path("size"), 2, "[width, height]", Range::positive());
    if (!wh) return std::nullopt;
    if (std::min((*wh)[0], (*wh)[1]) < min_side) {
      log_.at_value(o.path("size"), "each side must be at least " + format_number(min_side) +
                                        " m (Box2D's linear slop), got [" +
                                        format_number((*wh)[0]) + ", " + format_number((*wh)[1]) +
                                        "]");
      return std::nullopt;
    }
    return Vec2{static_cast<float>((*wh)[0]), static_cast<float>((*wh)[1])};
  }

  void read_obstacles(const Json* v) {
    if (!v || !values_.expect_array(*v, "obstacles")) return;
    static const std::vector<ShapeKeys> shapes = {{"box", {"center", "size", "angle"}},
                                                  {"circle", {"center", "radius"}},
                                                  {"segment", {"a", "b", "thickness"}}};
    for (std::size_t i = 0; i < v->size(); ++i) {
      ObjectReader o(values_, (*v)[i], element_path("obstacles", i),
                     {"name", "shape", "friction", "stickiness"});
      if (!o.ok()) continue;
      Obstacle ob;
      if (auto name = o.string("name")) ob.name = *name;
      const std::string shape = read_shape(o, shapes, "obstacle");
      if (shape == "box") {
        ob.shape = Obstacle::Shape::kBox;
        if (auto c = o.required_vec2("center")) ob.center = *c;
        if (auto size = read_size(o)) ob.half_extents = *size * 0.5f;
        if (auto a = o.number("angle")) ob.angle = static_cast<float>(*a);
      } else if (shape == "circle") {
        ob.shape = Obstacle::Shape::kCircle;
        if (auto c = o.required_vec2("center")) ob.center = *c;
        if (auto r = o.required_number("radius", Range::positive()))
          ob.radius = static_cast<float>(*r);
      } else if (shape == "segment") {
        ob.shape = Obstacle::Shape::kSegment;
        const auto a = o.required_vec2("a"), b = o.required_vec2("b");
        if (auto t = o.number("thickness", Range::positive()))
          ob.thickness = static_cast<float>(*t);
        if (a && b) {
          if (a->x == b->x && a->y == b->y) {
            log_.at_value(o.path("b"), "must differ from a, got [" + short_number(b->x) + ", " +
                                           short_number(b->y) + "] for both");
          } else {
            // The segment, and the thin box it amounts to.
            ob.a = *a;
            ob.b = *b;
            ob.center = (*a + *b) * 0.5f;
            ob.half_extents = {length(*b - *a) * 0.5f, ob.thickness * 0.5f};
            ob.angle = portable_atan2(b->y - a->y, b->x - a->x);
          }
        }
      }
      if (auto f = o.number("friction", Range::unit())) ob.friction = static_cast<float>(*f);
      if (auto s = o.number("stickiness", Range::non_negative()))
        ob.stickiness = static_cast<float>(*s);
      o.finish();
      scene_.config.obstacles.push_back(ob);
    }
  }

  // ---- bodies ------------------------------------------------------------

  void read_bodies(const Json* v) {
    if (!v || !values_.expect_array(*v, "bodies")) return;
    static const std::vector<ShapeKeys> shapes = {
        {"box", {"size"}}, {"circle", {"radius"}}, {"polygon", {"vertices"}}};
    struct Name {
      std::string name;
      std::string path;  // of the "name" value, or of the body for a default name
      bool given = false;
    };
    std::vector<Name> names;
    for (std::size_t i = 0; i < v->size(); ++i) {
      const std::string path = element_path("bodies", i);
      ObjectReader o(
          values_, (*v)[i], path,
          {"name", "shape", "position", "angle", "velocity", "angular_velocity", "density",
           "friction", "restitution", "dynamic", "particle_friction", "stickiness"});
      if (!o.ok()) continue;
      BodyDef b;
      b.name = "body" + std::to_string(i);
      if (o.get("name")) {
        if (auto name = o.string("name")) {
          if (name->empty()) {
            log_.at_value(o.path("name"), "must not be empty");
          } else {
            b.name = *name;
            names.push_back({*name, o.path("name"), true});
          }
        }
      } else {
        names.push_back({b.name, path, false});
      }

      const std::string shape = read_shape(o, shapes, "body");
      // The shape's outline relative to the body origin (a circle: its radius).
      std::optional<std::vector<Point>> outline;
      std::optional<double> radius;
      if (shape == "box") {
        b.shape = BodyDef::Shape::kBox;
        if (auto size = read_size(o, kMinBodyFeature)) {
          b.half_extents = *size * 0.5f;
          const double hx = b.half_extents.x, hy = b.half_extents.y;
          outline = std::vector<Point>{{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
        }
      } else if (shape == "circle") {
        b.shape = BodyDef::Shape::kCircle;
        if (auto r = o.required_number("radius", Range::at_least(0.5 * kMinBodyFeature))) {
          b.radius = static_cast<float>(*r);
          radius = b.radius;
        }
      } else if (shape == "polygon") {
        b.shape = BodyDef::Shape::kPolygon;
        if (auto vertices = read_vertices(o, kMaxBodyVertices, convex_polygon_problem)) {
          outline = counter_clockwise(std::move(*vertices));
          for (const Point& p : *outline)
            b.vertices.push_back({static_cast<float>(p.x), static_cast<float>(p.y)});
        }
      }

      const auto position = o.required_vec2("position");
      if (position) b.position = *position;
      bool angle_ok = true;
      if (o.get("angle")) {
        const auto angle = o.number("angle");
        angle_ok = angle.has_value();
        if (angle) b.angle = static_cast<float>(*angle);
      }
      if (auto x = o.number("density", Range::positive())) b.density = static_cast<float>(*x);
      if (auto x = o.number("friction", Range::unit())) b.friction = static_cast<float>(*x);
      if (auto x = o.number("restitution", Range::unit())) b.restitution = static_cast<float>(*x);
      if (auto x = o.number("particle_friction", Range::unit()))
        b.particle_friction = static_cast<float>(*x);
      if (auto x = o.number("stickiness", Range::non_negative()))
        b.stickiness = static_cast<float>(*x);
      if (auto dynamic = o.boolean("dynamic")) b.dynamic = *dynamic;
      if (b.dynamic) {
        if (auto vel = o.vec2("velocity")) b.linear_velocity = *vel;
        if (auto w = o.number("angular_velocity")) b.angular_velocity = static_cast<float>(*w);
      } else {
        // A static body never moves: a velocity would be silently ignored.
        for (const char* key : {"velocity", "angular_velocity"})
          if (o.get(key))
            log_.at_key(o.path(key), std::string("key \"") + key +
                                         "\" does not apply to a static body (\"dynamic\": "
                                         "false)");
      }
      o.finish();

      if (domain_ok_ && position && angle_ok && (outline || radius)) {
        const Point at = point(*position);
        const Extent e =
            radius ? Extent{{at.x - *radius, at.y - *radius}, {at.x + *radius, at.y + *radius}}
                   : placed_extent(*outline, at, b.angle);
        if (!inside_domain(e.min) || !inside_domain(e.max))
          log_.at_value(path, "lies outside " + domain_text() + ": it spans [" +
                                  short_number(e.min.x) + ", " + short_number(e.max.x) + "] x [" +
                                  short_number(e.min.y) + ", " + short_number(e.max.y) + "]");
      }
      scene_.config.bodies.push_back(std::move(b));
    }

    // Names are unique, default ones included (--set finds a body by name).
    std::map<std::string, const Name*> first;
    for (const Name& n : names)
      if (n.given) first.emplace(n.name, &n);
    for (const Name& n : names) {
      const auto it = first.find(n.name);
      if (it == first.end() || it->second == &n) continue;
      if (n.given)
        log_.at_value(n.path, "duplicate body name \"" + n.name + "\" (also " +
                                  parent_path(it->second->path) + ")");
      else
        log_.at_value(it->second->path, "duplicate body name \"" + n.name +
                                            "\" (also the default name of " + n.path +
                                            ", which has no \"name\")");
    }
  }

  IssueLog& log_;
  ValueReader values_;
  Scene scene_;
  bool domain_ok_ = false, spacing_ok_ = true, cap_ok_ = true;
  double width_ = 0, height_ = 0, spacing_ = 0.02;
  double block_particles_ = 0;  // what the blocks hold, counted before filling
  std::map<std::string, int> material_index_;
  std::vector<std::string> material_names_;
  std::set<int> used_;
  std::vector<Block> blocks_;
};

}  // namespace

Scene read_scene(const Json& doc, const std::string& default_name, IssueLog& log) {
  return SceneReader(log).read(doc, default_name);
}

}  // namespace ooze::scene_impl
