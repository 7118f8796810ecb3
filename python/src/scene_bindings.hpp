// ooze.Scene, ooze.load_scene, ooze.SceneError and ooze.SceneIssue.
#pragma once

#include <pybind11/pybind11.h>

#include "ooze/scene.hpp"

namespace ooze::python {

void bind_scenes(pybind11::module_& m);

// Raises ooze.SceneError for the error (call from a catch block's translation).
[[noreturn]] void raise_scene_error(const SceneLoadError& error);

// JSON text of a Python object, as json.dumps(value, indent=2) writes it.
std::string json_text(const pybind11::handle& value);

}  // namespace ooze::python
