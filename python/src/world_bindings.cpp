#include "world_bindings.hpp"

#include <pybind11/stl.h>

#include <chrono>
#include <cmath>

#include "app/run_report.hpp"
#include "app/tools.hpp"
#include "array_views.hpp"
#include "ooze/material_parameters.hpp"
#include "scene_bindings.hpp"
#include "world_handle.hpp"
#include "world_picture.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace ooze::python {

namespace {

PyObject* simulation_error_type = nullptr;
PyObject* state_file_error_type = nullptr;

Vec2 to_vec2(const py::object& value, const char* what) {
  const auto xy = py::cast<std::vector<float>>(value);
  if (xy.size() != 2 || !std::isfinite(xy[0]) || !std::isfinite(xy[1]))
    throw py::value_error(std::string(what) + " must be two finite numbers (x, y)");
  return {xy[0], xy[1]};
}

py::tuple to_tuple(Vec2 v) {
  return py::make_tuple(v.x, v.y);
}

float positive(float value, const char* what) {
  if (!(value > 0) || !std::isfinite(value))
    throw py::value_error(std::string(what) + " must be a finite number > 0");
  return value;
}

// A material by name or by index into World.material_names.
int material_index(const World& world, const py::object& material) {
  const std::vector<Material>& all = world.materials();
  if (py::isinstance<py::str>(material)) {
    const auto name = py::cast<std::string>(material);
    for (size_t k = 0; k < all.size(); ++k)
      if (all[k].name == name) return static_cast<int>(k);
    throw py::value_error("no material named '" + name + "' in this world");
  }
  const auto index = py::cast<long long>(material);
  if (index < 0 || index >= static_cast<long long>(all.size()))
    throw py::index_error("material index " + std::to_string(index) + " out of range");
  return static_cast<int>(index);
}

py::object failure_of(const World& world) {
  if (!world.failed()) return py::none();
  const Failure& f = world.failure();
  return py::dict("step"_a = f.step, "reason"_a = f.reason, "particle_ids"_a = f.particle_ids);
}

std::string failure_message(const World& world) {
  const Failure& f = world.failure();
  return "the simulation failed in step " + std::to_string(f.step) + ": " + f.reason;
}

[[noreturn]] void raise_failure(const std::string& message) {
  PyErr_SetString(simulation_error_type, message.c_str());
  throw py::error_already_set();
}

// One step with the GIL released; returns the time after it. The world's
// messages become Python warnings.
double step_once(WorldHandle& h) {
  std::vector<std::string> messages;
  std::string failure;
  double time = 0;
  {
    py::gil_scoped_release nogil;
    auto held = h.wait_lock();
    if (h.world().failed()) {
      failure = failure_message(h.world());
    } else {
      h.before_change();
      const auto start = std::chrono::steady_clock::now();
      h.world().step();
      h.wall_seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      h.after_change();
      messages = h.world().take_messages();
      if (h.world().failed()) failure = failure_message(h.world());
    }
    time = h.world().time();
  }
  for (const std::string& m : messages)
    if (PyErr_WarnEx(PyExc_RuntimeWarning, m.c_str(), 2) < 0) throw py::error_already_set();
  if (!failure.empty()) raise_failure(failure);
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  return time;
}

void step(WorldHandle& h, long long n) {
  if (n < 0) throw py::value_error("n must be >= 0");
  for (long long k = 0; k < n; ++k)
    step_once(h);
}

void run(const py::object& self, double seconds, const py::object& callback) {
  if (!(seconds >= 0) || !std::isfinite(seconds))
    throw py::value_error("seconds must be a finite number >= 0");
  auto& h = py::cast<WorldHandle&>(self);
  double now = 0, end = 0, time_step = 0;
  std::string failure;
  {
    py::gil_scoped_release nogil;
    auto held = h.wait_lock();
    if (h.world().failed()) failure = failure_message(h.world());
    now = h.world().time();
    end = now + seconds;
    time_step = h.world().settings().time_step;
  }
  if (!failure.empty()) raise_failure(failure);
  // As `ooze run --seconds`: steps until the end is reached within half a step.
  while (now + 0.5 * time_step < end) {
    now = step_once(h);
    if (!callback.is_none() && callback(self).is(py::bool_(false))) break;
  }
}

// A body from the keys of a scene file's "bodies" entry, checked by the scene reader.
size_t add_body(WorldHandle& h, const py::kwargs& keys) {
  float width = 0, height = 0;
  {
    auto held = h.lock();
    width = h.world().settings().width;
    height = h.world().settings().height;
  }
  // The JSON text is made before the lock is taken: json.dumps is Python code.
  py::dict doc("domain"_a = py::dict("width"_a = width, "height"_a = height));
  py::list bodies;
  bodies.append(keys);
  doc["bodies"] = bodies;
  const std::string text = json_text(doc);
  Scene scene;
  try {
    scene = parse_scene(text, "add_body");
  } catch (const SceneLoadError& e) {
    std::vector<SceneIssue> issues = e.issues();
    for (SceneIssue& issue : issues) {
      const std::string prefix = "bodies[0]";
      if (issue.path.rfind(prefix, 0) == 0) issue.path.erase(0, prefix.size());
      if (!issue.path.empty() && issue.path[0] == '.') issue.path.erase(0, 1);
      issue.line = issue.column = 0;
    }
    raise_scene_error(SceneLoadError(issues));
  }
  auto held = h.lock();
  h.before_change();
  const size_t index = h.world().add_body(scene.config.bodies.at(0));
  h.after_change();
  return index;
}

py::dict material_of(WorldHandle& h, const py::object& material) {
  auto held = h.lock();
  const Material& m = h.world().materials()[material_index(h.world(), material)];
  py::dict out("name"_a = m.name);
  for (const MaterialParameter& p : material_parameters())
    out[p.key] = m.*p.member;
  return out;
}

void set_material(WorldHandle& h, const py::object& material, const py::kwargs& values) {
  auto held = h.lock();
  const int index = material_index(h.world(), material);
  Material m = h.world().materials()[index];
  for (auto item : values) {
    const auto key = py::cast<std::string>(item.first);
    const MaterialParameter* found = nullptr;
    for (const MaterialParameter& p : material_parameters())
      if (key == p.key) found = &p;
    if (!found) {
      std::string known;
      for (const MaterialParameter& p : material_parameters())
        known += std::string(known.empty() ? "" : ", ") + p.key;
      throw py::key_error("no material parameter '" + key + "'; the keys are " + known);
    }
    m.*(found->member) = py::cast<float>(item.second);
  }
  h.world().set_material(index, m);  // std::invalid_argument: ValueError
  h.after_change();
}

py::list bodies_of(WorldHandle& h) {
  auto held = h.lock();
  py::list out;
  for (const BodyState& b : h.world().bodies()) {
    const char* shape = b.def.shape == BodyDef::Shape::kBox      ? "box"
                        : b.def.shape == BodyDef::Shape::kCircle ? "circle"
                                                                 : "polygon";
    out.append(py::dict("name"_a = b.def.name, "shape"_a = shape, "density"_a = b.def.density,
                        "dynamic"_a = b.def.dynamic, "position"_a = to_tuple(b.position),
                        "angle"_a = b.angle, "linear_velocity"_a = to_tuple(b.linear_velocity),
                        "angular_velocity"_a = b.angular_velocity));
  }
  return out;
}

py::object stats_of(WorldHandle& h) {
  std::string text;
  {
    auto held = h.lock();
    app::RunSummary summary;
    summary.wall_seconds = h.wall_seconds;
    summary.threads = h.world().threads();
    text = app::run_report_json(h.world(), h.report_materials(), summary, -1);
  }
  return py::module_::import("json").attr("loads")(text);  // Python code: not under the lock
}

void check_threads(int threads);

std::unique_ptr<WorldHandle> load_world(const std::string& path, int threads) {
  check_threads(threads);
  try {
    World world = World::load_file(path);
    world.set_threads(threads);
    std::vector<int> materials = world.materials_in_use();
    return std::make_unique<WorldHandle>(std::move(world), std::move(materials));
  } catch (const StateFileError& e) {
    PyErr_SetString(state_file_error_type, e.what());
    throw py::error_already_set();
  }
}

// A getter of the World as one of WorldHandle, run with the world's lock held.
template <class F>
auto locked(F f) {
  return [f](WorldHandle& h) {
    auto held = h.lock();
    return f(h.world());
  };
}

void check_threads(int threads) {
  if (threads < 0 || threads > 1024) throw py::value_error("threads must be 0 (all cores) to 1024");
}

}  // namespace

void bind_world(py::module_& m) {
  simulation_error_type = PyErr_NewExceptionWithDoc(
      "ooze.SimulationError",
      "The simulation failed: a NaN, or a particle faster than settings.blowup_speed.\n"
      "World.failure says where; the world steps no further.",
      PyExc_RuntimeError, nullptr);
  m.add_object("SimulationError", py::handle(simulation_error_type));
  state_file_error_type = PyErr_NewExceptionWithDoc(
      "ooze.StateFileError",
      "A state file that cannot be read: missing, not Ooze's, of another version, or damaged.",
      PyExc_ValueError, nullptr);
  m.add_object("StateFileError", py::handle(state_file_error_type));

  py::class_<WorldHandle> world(
      m, "World",
      "A running simulation (Clavet et al. 2005, docs/MODEL.md).\n\n"
      "Particle arrays (positions, velocities, ids, materials, density) are read-only\n"
      "NumPy views of the solver's own memory, not copies. A view is valid until the\n"
      "world next changes (a step, emit, erase, add_body or set_material): the solver\n"
      "reorders its particles every substep, so a particle's index changes, and an old\n"
      "view shows stale, mixed-up values. Reading one is never a crash, even after\n"
      "the world is closed or deleted: a view keeps the memory it points into. Use\n"
      "ids to follow particles, or order_by_id() for copies in id order.\n\n"
      "Stepping releases the GIL, so other Python threads run meanwhile. Another\n"
      "thread's call on this world while it steps raises RuntimeError, but a step,\n"
      "run or close waits for the step in progress.");
  world
      .def(py::init([](const Scene& scene, int threads) {
             check_threads(threads);
             WorldConfig config = scene.config;
             config.threads = threads;
             return std::make_unique<WorldHandle>(World(config), scene.used_materials);
           }),
           "scene"_a, "threads"_a = 0,
           "A world built from a scene. threads: worker threads, 0 = all cores; results\n"
           "are bit-identical for any count.")
      .def_static("load", &load_world, "path"_a, "threads"_a = 0,
                  "A world from a state file (World.save, `ooze run --save`); it continues\n"
                  "bit-identically. Raises ooze.StateFileError.")
      .def(
          "save",
          [](WorldHandle& h, const std::string& path) {
            auto held = h.lock();
            h.world().save_file(path);
          },
          "path"_a,
          "Writes the whole state, byte for byte the file `ooze run --save` writes for\n"
          "the same state.")
      .def("step", &step, "n"_a = 1,
           "Advances n time steps (settings.time_step each, in substeps), with the GIL\n"
           "released. Raises ooze.SimulationError when the world fails.")
      .def("run", &run, "seconds"_a, "callback"_a = py::none(),
           "Advances the simulated time by seconds, as `ooze run --seconds` does (whole\n"
           "steps, to within half a step). callback(world), if given, runs after every\n"
           "step; returning False stops the run. Raises ooze.SimulationError when the\n"
           "world fails.")
      .def_property_readonly("time", locked([](const World& w) { return w.time(); }),
                             "Simulated seconds.")
      .def_property_readonly("step_count", locked([](const World& w) { return w.step_count(); }),
                             "Steps taken.")
      .def_property_readonly("substeps", locked([](const World& w) { return w.last_substeps(); }),
                             "Substeps of the last step.")
      .def_property_readonly("particle_count",
                             locked([](const World& w) { return w.particle_count(); }),
                             "How many particles there are now (also len(world)).")
      .def("__len__", locked([](const World& w) { return w.particle_count(); }))
      .def_property_readonly("failed", locked([](const World& w) { return w.failed(); }),
                             "Whether the simulation failed (see failure).")
      .def_property_readonly("failure", locked(failure_of),
                             "None, or a dict with the step, the reason and the first "
                             "particle ids affected.")
      .def_property(
          "gravity", locked([](const World& w) { return to_tuple(w.settings().gravity); }),
          [](WorldHandle& h, const py::object& g) {
            const Vec2 gravity = to_vec2(g, "gravity");
            auto held = h.lock();
            h.world().set_gravity(gravity);
          },
          "Gravity (x, y) in m/s^2; set it between steps.")
      .def_property(
          "threads", locked([](const World& w) { return w.threads(); }),
          [](WorldHandle& h, int threads) {
            check_threads(threads);
            auto held = h.lock();
            h.world().set_threads(threads);
          },
          "Worker threads (set 0 for all cores). Results do not depend on it.")
      .def_property_readonly("positions", &positions_view,
                             "N x 2 float32, m: a read-only view, valid until the next change "
                             "(see World). Row i is particle ids[i].")
      .def_property_readonly("velocities", &velocities_view,
                             "N x 2 float32, m/s: a read-only view, valid until the next change.")
      .def_property_readonly("ids", &ids_view,
                             "N uint32: each particle's stable id, in the solver's current "
                             "order (it changes every substep). A read-only view.")
      .def_property_readonly("materials", &materials_view,
                             "N uint16: each particle's index into material_names. A "
                             "read-only view.")
      .def_property_readonly("density", &density_view,
                             "N float32, kg/m^3: the material's density scaled by the kernel "
                             "density over the rest density, computed once per state. A "
                             "read-only view.")
      .def("order_by_id", &arrays_by_id, "density"_a = true,
           "Copies of ids, positions, velocities, materials and (unless density=False,\n"
           "which saves a neighbour pass) density, in id order, as a dict of NumPy arrays.")
      .def_property_readonly("material_names", locked([](const World& w) {
                               std::vector<std::string> names;
                               for (const Material& mat : w.materials())
                                 names.push_back(mat.name);
                               return names;
                             }),
                             "Every material of the world, by index.")
      .def("material", &material_of, "material"_a,
           "A material's parameters (by name or index) with the keys of scene files.")
      .def("set_material", &set_material, "material"_a,
           "Sets material parameters by the keys of scene files, as keyword arguments:\n"
           "world.set_material('water', viscosity_linear=0.5). Raises ValueError for a\n"
           "value out of range, KeyError for an unknown key.")
      .def(
          "emit",
          [](WorldHandle& h, const py::object& material, const py::object& center, float radius,
             const py::object& velocity) {
            const Vec2 c = to_vec2(center, "center"), v = to_vec2(velocity, "velocity");
            positive(radius, "radius");
            auto held = h.lock();
            const WorldSettings& s = h.world().settings();
            if (radius > std::max(s.width, s.height))
              throw py::value_error("radius must be at most the domain's size");
            const int index = material_index(h.world(), material);
            h.before_change();
            const size_t added = app::emit_disc(h.world(), c, radius, v, index);
            h.after_change();
            return added;
          },
          "material"_a, "center"_a, "radius"_a, "velocity"_a = py::make_tuple(0, 0),
          "Adds particles of a material (name or index) on the lattice inside a disc, "
          "skipping places already taken, as the sandbox's brush does. Returns how many.")
      .def(
          "erase",
          [](WorldHandle& h, const py::object& center, float radius) {
            const Vec2 c = to_vec2(center, "center");
            positive(radius, "radius");
            auto held = h.lock();
            h.before_change();
            const size_t removed = h.world().remove_particles_in_circle(c, radius);
            h.after_change();
            return removed;
          },
          "center"_a, "radius"_a, "Removes the particles within a disc. Returns how many.")
      .def("add_body", &add_body,
           "Adds a rigid body now, with the keys of a scene file's bodies entry\n"
           "(docs/SCENES.md): world.add_body(shape='box', size=[0.2, 0.2],\n"
           "position=[1, 1], density=500). The particles inside it are removed. Returns\n"
           "its index into bodies. Raises ooze.SceneError naming the key.")
      .def_property_readonly("bodies", &bodies_of,
                             "Each rigid body as a dict: name, shape, density, dynamic, "
                             "position, angle, linear_velocity, angular_velocity.")
      .def("stats", &stats_of,
           "The fields of `ooze run --report` as a dict: steps, sim_time, particles,\n"
           "state_hash, density_error, materials, bodies, failure, ...")
      .def("state_hash", locked([](const World& w) { return w.state_hash(); }),
           "A 64-bit digest of all positions, velocities, ids and springs; the CLI prints "
           "it as f'{h:016x}'.")
      .def(
          "render",
          [](WorldHandle& h, const std::string& path, std::pair<int, int> size,
             const std::string& view, const std::string& caption) {
            auto held = h.lock();
            render_png(h.world(), path, size.first, size.second, view, caption);
          },
          "path"_a, "size"_a = std::make_pair(1280, 720), "view"_a = "surface", "caption"_a = "",
          "Writes a PNG of the world through the headless renderer of `ooze render`\n"
          "(EGL, else an Xvfb of its own). view: surface, particles, density or\n"
          "velocity; size: (width, height) in pixels.")
      .def(
          "close",
          [](WorldHandle& h) {
            py::gil_scoped_release nogil;  // a step in another thread may hold the world
            h.close();
          },
          "Frees the world (once no array view holds it). Any later use raises "
          "RuntimeError; views already taken stay readable.")
      .def_property_readonly(
          "closed", [](const WorldHandle& h) { return h.closed(); }, "Whether close() was called.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__",
           [](WorldHandle& h, py::args) {
             py::gil_scoped_release nogil;
             h.close();
           })
      .def("__repr__", [](const WorldHandle& h) -> std::string {
        if (h.closed()) return "<ooze.World closed>";
        auto held = h.lock();
        return "<ooze.World t=" + std::to_string(h.world().time()) + " s, " +
               std::to_string(h.world().particle_count()) + " particles>";
      });
}

}  // namespace ooze::python
