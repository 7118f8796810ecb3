#include "scene_bindings.hpp"

#include <pybind11/stl.h>

namespace py = pybind11;
using namespace pybind11::literals;

namespace ooze::python {

namespace {

PyObject* scene_error_type = nullptr;

const char* kSceneErrorDoc =
    "A scene that does not load. Nothing of it was built.\n\n"
    "issues: every problem, each an ooze.SceneIssue with origin, line, column,\n"
    "path (the JSON path, such as 'materials[0].viscosity_linear') and message.\n"
    "origin, line, column, path and message: those of the first problem.";

// --set style overrides from a dict of JSON path -> value.
std::vector<std::string> override_strings(const py::object& overrides) {
  std::vector<std::string> out;
  if (overrides.is_none()) return out;
  for (auto item : py::cast<py::dict>(overrides))
    out.push_back(py::cast<std::string>(item.first) + "=" + json_text(item.second));
  return out;
}

}  // namespace

std::string json_text(const py::handle& value) {
  return py::cast<std::string>(py::module_::import("json").attr("dumps")(value, "indent"_a = 2));
}

void raise_scene_error(const SceneLoadError& error) {
  py::gil_scoped_acquire gil;
  py::list issues;
  for (const SceneIssue& issue : error.issues())
    issues.append(py::cast(issue));
  py::object exc = py::reinterpret_borrow<py::object>(scene_error_type)(error.what());
  exc.attr("issues") = issues;
  const SceneIssue first = error.issues().empty() ? SceneIssue{} : error.issues().front();
  exc.attr("origin") = first.origin;
  exc.attr("line") = first.line;
  exc.attr("column") = first.column;
  exc.attr("path") = first.path;
  exc.attr("message") = first.message;
  PyErr_SetObject(scene_error_type, exc.ptr());
  throw py::error_already_set();
}

void bind_scenes(py::module_& m) {
  scene_error_type =
      PyErr_NewExceptionWithDoc("ooze.SceneError", kSceneErrorDoc, PyExc_ValueError, nullptr);
  m.add_object("SceneError", py::handle(scene_error_type));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneLoadError& e) {
      raise_scene_error(e);
    }
  });

  py::class_<SceneIssue>(m, "SceneIssue", "One problem in a scene (see SceneError).")
      .def_readonly("origin", &SceneIssue::origin, "The file, '<dict>', or '--set KEY=VALUE'.")
      .def_readonly("line", &SceneIssue::line, "1-based; 0 when unknown.")
      .def_readonly("column", &SceneIssue::column, "1-based; 0 when unknown.")
      .def_readonly("path", &SceneIssue::path, "The JSON path, such as 'blocks[1].max'.")
      .def_readonly("message", &SceneIssue::message, "What is wrong, and what is allowed.")
      .def("__str__", &SceneIssue::format)
      .def("__repr__", [](const SceneIssue& i) { return "<ooze.SceneIssue " + i.format() + ">"; });

  py::class_<Scene>(m, "Scene",
                    "A validated scene: what ooze.World(scene) builds. Make one with\n"
                    "ooze.load_scene, Scene.from_dict or Scene.from_json.")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& origin, const py::object& overrides) {
            return parse_scene(text, origin, override_strings(overrides));
          },
          "text"_a, "origin"_a = "<string>", "overrides"_a = py::none(),
          "A scene from JSON text (docs/SCENES.md), checked as strictly as a scene file.\n"
          "origin names the text in messages. overrides: a dict of JSON path -> value,\n"
          "as `ooze run --set`. Raises ooze.SceneError.")
      .def_static(
          "from_dict",
          [](const py::dict& d, const std::string& origin, const py::object& overrides) {
            return parse_scene(json_text(d), origin, override_strings(overrides));
          },
          "scene"_a, "origin"_a = "<dict>", "overrides"_a = py::none(),
          "A scene from a dict with the keys of a scene file (docs/SCENES.md). Problems\n"
          "name their JSON path, and the line and column in json.dumps(scene, indent=2).\n"
          "Raises ooze.SceneError.")
      .def_readonly("name", &Scene::name, "The scene's name, else its file stem or built-in name.")
      .def_readonly("description", &Scene::description, "The scene's description; may be empty.")
      .def_property_readonly(
          "material_names",
          [](const Scene& s) {
            std::vector<std::string> names;
            for (int k : s.used_materials)
              names.push_back(s.config.materials[k].name);
            return names;
          },
          "The names of the materials the scene uses.")
      .def_property_readonly(
          "particle_count", [](const Scene& s) { return s.config.particles.size(); },
          "How many particles the scene starts with.")
      .def("__repr__", [](const Scene& s) {
        return "<ooze.Scene '" + s.name + "', " + std::to_string(s.config.particles.size()) +
               " particles>";
      });

  m.def(
      "load_scene",
      [](const std::string& name_or_path, const py::object& overrides) {
        return load_scene(name_or_path, override_strings(overrides));
      },
      "name_or_path"_a, "overrides"_a = py::none(),
      "A scene file, or where no such file exists, the built-in scene of that name\n"
      "(ooze.builtin_scenes()). overrides: a dict of JSON path -> value, as\n"
      "`ooze run --set`, for example {'materials[0].viscosity_linear': 0.5}.\n"
      "Raises ooze.SceneError.");
  m.def(
      "builtin_scenes",
      [] {
        std::vector<std::string> names;
        for (const BuiltinScene& s : builtin_scenes())
          names.push_back(s.name);
        return names;
      },
      "The names of the built-in scenes.");
}

}  // namespace ooze::python
