// ooze.DatasetSpec (the compiled half of ooze.dataset) and the boundary
// particles a dataset samples on walls, obstacles and bodies.
#pragma once

#include <pybind11/pybind11.h>

namespace ooze::python {

void bind_datasets(pybind11::module_& m);

}  // namespace ooze::python
