// The compiled part of the Python package ooze (python/ooze/__init__.py
// re-exports it). docs/PYTHON.md is its tutorial.
#include <pybind11/pybind11.h>

#include "dataset_bindings.hpp"
#include "scene_bindings.hpp"
#include "world_bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "Ooze, a 2D viscoelastic particle fluid (Clavet, Beaudoin & Poulin 2005), "
      "from Python.";
  ooze::python::bind_scenes(m);
  ooze::python::bind_world(m);
  ooze::python::bind_datasets(m);
}
