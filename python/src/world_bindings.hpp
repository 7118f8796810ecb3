// ooze.World, ooze.SimulationError and ooze.StateFileError.
#pragma once

#include <pybind11/pybind11.h>

namespace ooze::python {

void bind_world(pybind11::module_& m);

}  // namespace ooze::python
