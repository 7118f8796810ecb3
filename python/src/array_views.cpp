#include "array_views.hpp"

#include <algorithm>
#include <numeric>

namespace py = pybind11;

namespace ooze::python {

namespace {

// Where an empty array points: NumPy needs an address, and the world's may be null.
alignas(8) const float kNoParticles[2] = {0, 0};

template <class T>
py::array view_of(WorldHandle& handle, std::vector<py::ssize_t> shape,
                  std::vector<py::ssize_t> strides, const T* data) {
  WorldHandle::ViewOwner* owner = handle.new_view_owner();
  py::capsule base(owner, [](void* p) { delete static_cast<WorldHandle::ViewOwner*>(p); });
  const void* at = shape[0] > 0 ? static_cast<const void*>(data) : kNoParticles;
  py::array view(py::dtype::of<T>(), std::move(shape), std::move(strides), at, base);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

// Two float arrays as the columns of one N x 2 array: the row stride is one
// float, the column stride the distance from the first array to the second.
py::array pair_view(WorldHandle& handle, const float* first, const float* second) {
  const auto n = static_cast<py::ssize_t>(handle.world().particle_count());
  const py::ssize_t column =
      n > 0 ? reinterpret_cast<const char*>(second) - reinterpret_cast<const char*>(first) : 4;
  return view_of(handle, {n, 2}, {4, column}, first);
}

template <class T>
py::array column_view(WorldHandle& handle, const T* data) {
  const auto n = static_cast<py::ssize_t>(handle.world().particle_count());
  return view_of(handle, {n}, {static_cast<py::ssize_t>(sizeof(T))}, data);
}

template <class T>
py::array_t<T> gathered(const T* data, const std::vector<uint32_t>& order) {
  py::array_t<T> out(static_cast<py::ssize_t>(order.size()));
  T* o = out.mutable_data();
  for (size_t k = 0; k < order.size(); ++k)
    o[k] = data[order[k]];
  return out;
}

py::array_t<float> gathered_pairs(const float* first, const float* second,
                                  const std::vector<uint32_t>& order) {
  py::array_t<float> out({static_cast<py::ssize_t>(order.size()), py::ssize_t{2}});
  float* o = out.mutable_data();
  for (size_t k = 0; k < order.size(); ++k) {
    o[2 * k] = first[order[k]];
    o[2 * k + 1] = second[order[k]];
  }
  return out;
}

}  // namespace

py::array positions_view(WorldHandle& handle) {
  auto held = handle.lock();
  return pair_view(handle, handle.world().x(), handle.world().y());
}

py::array velocities_view(WorldHandle& handle) {
  auto held = handle.lock();
  return pair_view(handle, handle.world().vx(), handle.world().vy());
}

py::array ids_view(WorldHandle& handle) {
  auto held = handle.lock();
  return column_view(handle, handle.world().id());
}

py::array materials_view(WorldHandle& handle) {
  auto held = handle.lock();
  return column_view(handle, handle.world().material_index());
}

py::array density_view(WorldHandle& handle) {
  auto held = handle.lock();
  const std::shared_ptr<std::vector<float>>& rho = handle.densities();
  const auto n = static_cast<py::ssize_t>(rho->size());
  return view_of(handle, {n}, {py::ssize_t{4}}, rho->data());
}

py::dict arrays_by_id(WorldHandle& handle, bool density) {
  auto held = handle.lock();
  const World& w = handle.world();
  std::vector<uint32_t> order(w.particle_count());
  std::iota(order.begin(), order.end(), 0u);
  const uint32_t* id = w.id();
  std::sort(order.begin(), order.end(), [id](uint32_t a, uint32_t b) { return id[a] < id[b]; });
  py::dict out;
  out["ids"] = gathered(id, order);
  out["positions"] = gathered_pairs(w.x(), w.y(), order);
  out["velocities"] = gathered_pairs(w.vx(), w.vy(), order);
  out["materials"] = gathered(w.material_index(), order);
  if (density) out["density"] = gathered(handle.densities()->data(), order);
  return out;
}

}  // namespace ooze::python
