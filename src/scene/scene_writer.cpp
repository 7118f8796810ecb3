// save_scene: a World's current state as scene JSON (docs/SCENES.md, "Saving
// a scene"), which parse_scene reads back into the same state as far as the
// format can say it.
//
// Written exactly (every number as the shortest decimal that reads back as the
// same 32-bit float): the settings, every material in use or changed, the
// cohesion table, the particles' positions, velocities and materials (one
// "points" block per material), sources, drains, obstacles, and each body's
// definition with its current pose and velocity.
//
// Not expressible, so not written:
// - Springs. A plastic material makes its springs again when the scene is
//   loaded (with every neighbour, at the current distances); an elastic one
//   when a particle is born, which a loaded particle is. Neither keeps the
//   rest lengths, nor the tears, of the saved world.
// - The clock: a loaded scene starts at t = 0. Sources are written relative to
//   now (start and stop moved back by the current time, limit reduced by what
//   was emitted), and a source that has finished is left out.
// - Particles' remaining lifetimes (loaded particles live forever), the random
//   number state (the scene's seed is written), the fractional particle a
//   source owes, and the substep count of the last step.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>

#include "../sim/world_state.hpp"  // the sources' emitted counts
#include "json_reader.hpp"
#include "ooze/material_parameters.hpp"
#include "ooze/scene.hpp"
#include "ooze/world.hpp"
#include "scene_schema.hpp"

namespace ooze {

namespace {

using scene_impl::Json;

// The shortest decimal that the loader (JSON number -> double -> float) reads
// back as exactly f, as a JSON number.
Json number(float f) {
  char buffer[64];
  const auto shortest = std::to_chars(buffer, buffer + sizeof buffer - 1, f);
  *shortest.ptr = '\0';
  double d = std::strtod(buffer, nullptr);
  // The shortest float string may lie so near the edge of f's rounding
  // interval that rounding through a double misses f: then 9 digits, which
  // always read back.
  if (static_cast<float>(d) != f) {
    const auto nine =
        std::to_chars(buffer, buffer + sizeof buffer - 1, f, std::chars_format::general, 9);
    *nine.ptr = '\0';
    d = std::strtod(buffer, nullptr);
  }
  return Json(d);
}

Json vec2(Vec2 v) {
  return Json::array({number(v.x), number(v.y)});
}

const char* spring_mode_name(SpringMode mode) {
  switch (mode) {
    case SpringMode::kElastic:
      return "elastic";
    case SpringMode::kPlastic:
      return "plastic";
    case SpringMode::kNone:
      break;
  }
  return "none";
}

bool same_material(const Material& a, const Material& b) {
  if (a.color.r != b.color.r || a.color.g != b.color.g || a.color.b != b.color.b ||
      a.springs != b.springs)
    return false;
  for (const MaterialParameter& p : material_parameters())
    if (a.*p.member != b.*p.member) return false;
  return true;
}

// Every field, so that the material reads back the same whatever the
// built-ins' defaults become.
Json material_json(const Material& m) {
  Json j = Json::object();
  j["name"] = m.name;
  j["color"] = Json::array({number(m.color.r), number(m.color.g), number(m.color.b)});
  for (const MaterialParameter& p : material_parameters())
    j[p.key] = number(m.*p.member);
  j["springs"] = spring_mode_name(m.springs);
  return j;
}

Json substeps_json(const SubstepPolicy& p) {
  if (p.fixed > 0) return p.fixed;
  const SubstepPolicy defaults;
  if (p.min == defaults.min && p.max == defaults.max && p.cfl == defaults.cfl) return "auto";
  return Json{{"min", p.min}, {"max", p.max}, {"cfl", number(p.cfl)}};
}

Json relaxation_json(const RelaxationPolicy& p) {
  return Json{{"iterations", p.iterations},
              {"normalised", p.normalised},
              {"tolerance", number(p.tolerance)},
              {"chebyshev", p.chebyshev},
              {"projection_cell", number(p.projection_cell)},
              {"pressure_masses", p.pressure_masses},
              {"cohesion_repulsion", p.cohesion_repulsion},
              {"attraction", p.attraction == AttractionLaw::kPressure ? "pressure" : "pairs"},
              {"body_boundary", p.body_boundary == BodyBoundaryModel::kGhosts ? "ghosts" : "table"},
              {"body_cohesion", number(p.body_cohesion)}};
}

Json obstacle_json(const Obstacle& o) {
  Json j = Json::object();
  if (!o.name.empty()) j["name"] = o.name;
  switch (o.shape) {
    case Obstacle::Shape::kBox:
      j["shape"] = "box";
      j["center"] = vec2(o.center);
      j["size"] = vec2(o.half_extents * 2.0f);
      j["angle"] = number(o.angle);
      break;
    case Obstacle::Shape::kCircle:
      j["shape"] = "circle";
      j["center"] = vec2(o.center);
      j["radius"] = number(o.radius);
      break;
    case Obstacle::Shape::kSegment:
      j["shape"] = "segment";
      j["a"] = vec2(o.a);
      j["b"] = vec2(o.b);
      j["thickness"] = number(o.thickness);
      break;
  }
  if (o.friction) j["friction"] = number(*o.friction);
  if (o.stickiness) j["stickiness"] = number(*o.stickiness);
  return j;
}

Json drain_json(const Drain& d) {
  Json j = Json::object();
  if (!d.name.empty()) j["name"] = d.name;
  if (d.shape == Drain::Shape::kBox) {
    j["shape"] = "box";
    j["center"] = vec2(d.center);
    j["size"] = vec2(d.half_extents * 2.0f);
  } else {
    j["shape"] = "circle";
    j["center"] = vec2(d.center);
    j["radius"] = number(d.radius);
  }
  return j;
}

// The source as it stands at time now, or null when it will emit nothing more.
Json source_json(const Source& s, const detail::SourceState& state, double now,
                 const std::string& material) {
  if (s.stop_time > 0 && now >= s.stop_time) return nullptr;
  if (s.limit > 0 && state.emitted >= s.limit) return nullptr;
  Json j = Json::object();
  if (!s.name.empty()) j["name"] = s.name;
  j["material"] = material;
  j["position"] = vec2(s.position);
  j["direction"] = vec2(s.direction);
  j["speed"] = number(s.speed);
  j["spread"] = number(s.spread);
  j["width"] = number(s.width);
  j["rate"] = number(s.rate);
  j["limit"] = s.limit > 0 ? s.limit - state.emitted : 0;
  j["lifetime"] = number(s.lifetime);
  j["start"] = number(static_cast<float>(std::max(0.0, s.start_time - now)));
  j["stop"] = number(s.stop_time > 0 ? static_cast<float>(s.stop_time - now) : 0.0f);
  return j;
}

Json body_json(const BodyState& b, const std::string& name) {
  const BodyDef& d = b.def;
  Json j = Json::object();
  j["name"] = name;
  switch (d.shape) {
    case BodyDef::Shape::kBox:
      j["shape"] = "box";
      j["size"] = vec2(d.half_extents * 2.0f);
      break;
    case BodyDef::Shape::kCircle:
      j["shape"] = "circle";
      j["radius"] = number(d.radius);
      break;
    case BodyDef::Shape::kPolygon: {
      j["shape"] = "polygon";
      Json vertices = Json::array();
      for (const Vec2& v : d.vertices)  // already counter-clockwise: read back unchanged
        vertices.push_back(vec2(v));
      j["vertices"] = std::move(vertices);
      break;
    }
  }
  j["position"] = vec2(b.position);
  j["angle"] = number(b.angle);
  if (d.dynamic) {  // a static body may not have velocities (and has none)
    j["velocity"] = vec2(b.linear_velocity);
    j["angular_velocity"] = number(b.angular_velocity);
  }
  j["density"] = number(d.density);
  j["friction"] = number(d.friction);
  j["restitution"] = number(d.restitution);
  j["dynamic"] = d.dynamic;
  if (d.particle_friction) j["particle_friction"] = number(*d.particle_friction);
  if (d.stickiness) j["stickiness"] = number(*d.stickiness);
  return j;
}

// A double as the shortest decimal that reads back as it (nlohmann's dump is
// exact too, but not always shortest: 0.010017532000000001), always with a
// fraction or an exponent so that it stays a float (-0.0 is not the integer 0).
std::string float_text(double d) {
  if (!std::isfinite(d)) return "null";  // as nlohmann writes it
  char buffer[64];
  // Fixed notation where it is readable (0.0005 rather than 5e-04).
  const double a = std::fabs(d);
  const bool fixed = a == 0 || (a >= 1e-5 && a < 1e15);
  const auto end = fixed
                       ? std::to_chars(buffer, buffer + sizeof buffer, d, std::chars_format::fixed)
                       : std::to_chars(buffer, buffer + sizeof buffer, d);
  std::string text(buffer, end.ptr);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

// Pretty-printed like nlohmann's dump(2), except that an array of scalars
// ([x, y], [r, g, b]) stays on one line: a points block is then one point per
// line rather than four, and error positions in it stay easy to read.
void write_json(const Json& v, int indent, std::string& out) {
  const auto newline = [&](int n) {
    out += '\n';
    out.append(static_cast<std::size_t>(n), ' ');
  };
  if (v.is_object() && !v.empty()) {
    out += '{';
    bool first = true;
    for (const auto& item : v.items()) {
      if (!first) out += ',';
      first = false;
      newline(indent + 2);
      out += Json(item.key()).dump();
      out += ": ";
      write_json(item.value(), indent + 2, out);
    }
    newline(indent);
    out += '}';
  } else if (v.is_array() && !v.empty()) {
    bool scalars = true;
    for (const Json& e : v)
      scalars = scalars && !e.is_structured();
    out += '[';
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i > 0) out += scalars ? ", " : ",";
      if (!scalars) newline(indent + 2);
      write_json(v[i], indent + 2, out);
    }
    if (!scalars) newline(indent);
    out += ']';
  } else if (v.is_number_float()) {
    out += float_text(v.get<double>());
  } else {
    out += v.dump();
  }
}

}  // namespace

std::string save_scene(const World& world, const std::string& name) {
  const WorldSettings& set = world.settings();
  const std::vector<Material>& materials = world.materials();
  const std::size_t n = world.particle_count();

  // Materials are named in the file: the names must say which is which.
  std::set<std::string> names;
  for (const Material& m : materials)
    if (m.name.empty() || !names.insert(m.name).second)
      throw std::invalid_argument(
          "cannot save the scene: material names must be non-empty and "
          "unique, got \"" +
          m.name + "\" twice or empty");
  const float* x = world.x();
  const float* y = world.y();
  const float* vx = world.vx();
  const float* vy = world.vy();
  const uint16_t* mat = world.material_index();
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(vx[i]) ||
        !std::isfinite(vy[i]))
      throw std::invalid_argument("cannot save the scene: particle " + std::to_string(i) +
                                  " has a position or velocity that is not finite");

  // What the scene uses: a material's particles are counted, a source's
  // material is used even before it emits.
  std::vector<std::size_t> count(materials.size(), 0);
  for (std::size_t i = 0; i < n; ++i)
    ++count[mat[i]];
  std::vector<bool> used(materials.size(), false);
  for (const int k : world.materials_in_use())
    used[static_cast<std::size_t>(k)] = true;

  Json doc = Json::object();
  if (!name.empty()) doc["name"] = name;
  char when[96];
  std::snprintf(when, sizeof when, "Saved at t = %.3f s (step %lld)", world.time(),
                static_cast<long long>(world.step_count()));
  doc["description"] = when;

  Json domain = {{"width", number(set.width)}, {"height", number(set.height)}};
  if (set.wall_friction >= 0) domain["friction"] = number(set.wall_friction);
  if (set.wall_stickiness >= 0) domain["stickiness"] = number(set.wall_stickiness);
  if (set.mirror_walls != WorldSettings{}.mirror_walls) domain["mirror_walls"] = set.mirror_walls;
  doc["domain"] = std::move(domain);
  doc["gravity"] = vec2(set.gravity);
  doc["time_step"] = number(set.time_step);
  doc["substeps"] = substeps_json(set.substeps);
  doc["relaxation"] = relaxation_json(set.relaxation);
  doc["h"] = number(set.h);
  doc["spacing"] = number(set.spacing);
  // The loader refuses more particles than the cap; a lowered cap (the sandbox's)
  // may be below what the world already holds.
  doc["particle_cap"] = std::max<int64_t>(set.particle_cap, static_cast<int64_t>(n));
  doc["seed"] = set.seed;
  doc["blowup_speed"] = number(set.blowup_speed);

  // A built-in is listed (as an override of all its fields) when it is used or
  // changed: one left out loads as the built-in, so as it was. A new material
  // is always listed, with every field (its base does not matter then).
  Json mats = Json::array();
  for (std::size_t k = 0; k < materials.size(); ++k) {
    const Material* builtin = find_builtin_material(materials[k].name);
    if (!builtin || used[k] || !same_material(*builtin, materials[k]))
      mats.push_back(material_json(materials[k]));
  }
  doc["materials"] = std::move(mats);

  Json cohesion = Json::array();
  for (std::size_t a = 0; a < materials.size(); ++a)
    for (std::size_t b = a + 1; b < materials.size(); ++b) {
      const float value = world.cohesion(static_cast<int>(a), static_cast<int>(b));
      if (value != 1.0f)
        cohesion.push_back({{"materials", Json::array({materials[a].name, materials[b].name})},
                            {"value", number(value)}});
    }
  doc["cohesion"] = std::move(cohesion);

  // One points block per material, in material order, each in the solver's
  // current particle order.
  std::vector<Json> positions(materials.size()), velocities(materials.size());
  for (std::size_t i = 0; i < n; ++i) {
    positions[mat[i]].push_back(vec2({x[i], y[i]}));
    velocities[mat[i]].push_back(vec2({vx[i], vy[i]}));
  }
  Json blocks = Json::array();
  for (std::size_t k = 0; k < materials.size(); ++k) {
    if (count[k] == 0) continue;
    Json block = Json::object();
    block["shape"] = "points";
    block["material"] = materials[k].name;
    block["positions"] = std::move(positions[k]);
    block["velocities"] = std::move(velocities[k]);
    blocks.push_back(std::move(block));
  }
  doc["blocks"] = std::move(blocks);

  Json sources = Json::array();
  const auto& source_state = world.state().source_state;
  for (std::size_t k = 0; k < world.sources().size(); ++k) {
    const Source& s = world.sources()[k];
    Json j = source_json(s, k < source_state.size() ? source_state[k] : detail::SourceState{},
                         world.time(), materials[static_cast<std::size_t>(s.material)].name);
    if (!j.is_null()) sources.push_back(std::move(j));
  }
  doc["sources"] = std::move(sources);

  Json drains = Json::array();
  for (const Drain& d : world.drains())
    drains.push_back(drain_json(d));
  doc["drains"] = std::move(drains);

  Json obstacles = Json::array();
  for (const Obstacle& o : world.obstacles())
    obstacles.push_back(obstacle_json(o));
  doc["obstacles"] = std::move(obstacles);

  // Body names must be unique and non-empty: a nameless body gets the default
  // name the loader would give it, a repeated name a suffix.
  Json bodies = Json::array();
  std::set<std::string> body_names;
  for (const BodyState& b : world.bodies())
    if (!b.def.name.empty()) body_names.insert(b.def.name);
  std::set<std::string> written;
  for (std::size_t k = 0; k < world.bodies().size(); ++k) {
    const BodyState& b = world.bodies()[k];
    std::string body_name = b.def.name.empty() ? "body" + std::to_string(k) : b.def.name;
    if (written.count(body_name) || (b.def.name.empty() && body_names.count(body_name))) {
      const std::string base = body_name;
      for (int suffix = 2; written.count(body_name) || body_names.count(body_name); ++suffix)
        body_name = base + "_" + std::to_string(suffix);
    }
    written.insert(body_name);
    bodies.push_back(body_json(b, body_name));
  }
  doc["bodies"] = std::move(bodies);

  std::string out;
  write_json(doc, 0, out);
  out += '\n';
  return out;
}

}  // namespace ooze
