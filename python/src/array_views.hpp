// The particle arrays of a World as read-only NumPy arrays over the solver's
// own memory: no copy, valid until the world next changes (world_handle.hpp
// says why reading one later still never touches freed memory).
#pragma once

#include <pybind11/numpy.h>

#include "world_handle.hpp"

namespace ooze::python {

// Each takes the handle's lock itself.
pybind11::array positions_view(WorldHandle& handle);   // N x 2 float32
pybind11::array velocities_view(WorldHandle& handle);  // N x 2 float32
pybind11::array ids_view(WorldHandle& handle);         // N uint32
pybind11::array materials_view(WorldHandle& handle);   // N uint16
pybind11::array density_view(WorldHandle& handle);     // N float32, kg/m^3

// Copies of every array, reordered by particle id (density only if asked:
// it costs a neighbour pass).
pybind11::dict arrays_by_id(WorldHandle& handle, bool density);

}  // namespace ooze::python
