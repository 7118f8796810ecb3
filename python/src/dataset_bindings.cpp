#include "dataset_bindings.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>

#include "ooze/dataset_spec.hpp"
#include "world_handle.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace ooze::python {

namespace {

Split split_of(const std::string& name) {
  if (name == "train") return Split::kTrain;
  if (name == "valid") return Split::kValid;
  if (name == "test") return Split::kTest;
  throw py::value_error("split must be train, valid or test, got '" + name + "'");
}

// Points every `spacing` along the segment from a to b, a included, b not.
void sample_segment(Vec2 a, Vec2 b, float spacing, std::vector<Vec2>* out) {
  const float length = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(std::ceil(length / spacing)));
  for (int k = 0; k < n; ++k) {
    const float t = static_cast<float>(k) / n;
    out->push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
  }
}

void sample_polygon(const std::vector<Vec2>& corners, float spacing, std::vector<Vec2>* out) {
  for (size_t k = 0; k < corners.size(); ++k)
    sample_segment(corners[k], corners[(k + 1) % corners.size()], spacing, out);
}

void sample_circle(Vec2 center, float radius, float spacing, std::vector<Vec2>* out) {
  const int n = std::max(8, static_cast<int>(std::ceil(2 * M_PI * radius / spacing)));
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    out->push_back({center.x + radius * static_cast<float>(std::cos(a)),
                    center.y + radius * static_cast<float>(std::sin(a))});
  }
}

std::vector<Vec2> box_corners(Vec2 center, Vec2 half, float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  std::vector<Vec2> corners;
  for (Vec2 d :
       {Vec2{-half.x, -half.y}, Vec2{half.x, -half.y}, Vec2{half.x, half.y}, Vec2{-half.x, half.y}})
    corners.push_back({center.x + c * d.x - s * d.y, center.y + s * d.x + c * d.y});
  return corners;
}

void sample_obstacle(const Obstacle& o, float spacing, std::vector<Vec2>* out) {
  switch (o.shape) {
    case Obstacle::Shape::kBox:
      sample_polygon(box_corners(o.center, o.half_extents, o.angle), spacing, out);
      break;
    case Obstacle::Shape::kCircle:
      sample_circle(o.center, o.radius, spacing, out);
      break;
    case Obstacle::Shape::kSegment: {
      // Its two long sides, thickness apart.
      const float dx = o.b.x - o.a.x, dy = o.b.y - o.a.y, len = std::hypot(dx, dy);
      const Vec2 n{len > 0 ? -dy / len * 0.5f * o.thickness : 0,
                   len > 0 ? dx / len * 0.5f * o.thickness : 0};
      sample_polygon({{o.a.x + n.x, o.a.y + n.y},
                      {o.b.x + n.x, o.b.y + n.y},
                      {o.b.x - n.x, o.b.y - n.y},
                      {o.a.x - n.x, o.a.y - n.y}},
                     spacing, out);
      break;
    }
  }
}

// A body's outline in its own frame (origin at its position, angle 0).
std::vector<Vec2> body_outline(const BodyDef& b, float spacing) {
  std::vector<Vec2> out;
  if (b.shape == BodyDef::Shape::kBox)
    sample_polygon(box_corners({0, 0}, b.half_extents, 0), spacing, &out);
  else if (b.shape == BodyDef::Shape::kCircle)
    sample_circle({0, 0}, b.radius, spacing, &out);
  else
    sample_polygon(b.vertices, spacing, &out);
  return out;
}

py::array_t<float> as_array(const std::vector<Vec2>& points) {
  py::array_t<float> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  float* p = a.mutable_data();
  for (size_t k = 0; k < points.size(); ++k) {
    p[2 * k] = points[k].x;
    p[2 * k + 1] = points[k].y;
  }
  return a;
}

py::dict boundary_samples(WorldHandle& h, float spacing) {
  if (!(spacing > 0) || !std::isfinite(spacing))
    throw py::value_error("spacing must be a finite number > 0");
  auto held = h.lock();
  const World& w = h.world();
  const WorldSettings& s = w.settings();
  std::vector<Vec2> fixed;
  sample_polygon({{0, 0}, {s.width, 0}, {s.width, s.height}, {0, s.height}}, spacing, &fixed);
  for (const Obstacle& o : w.obstacles())
    sample_obstacle(o, spacing, &fixed);
  py::list bodies;
  for (const BodyState& b : w.bodies())
    bodies.append(as_array(body_outline(b.def, spacing)));
  return py::dict("fixed"_a = as_array(fixed), "bodies"_a = bodies);
}

}  // namespace

void bind_datasets(py::module_& m) {
  py::class_<DatasetSpec>(m, "DatasetSpec",
                          "A dataset spec (docs/DATASETS.md), checked as strictly as a scene.")
      .def_static("load", &load_dataset_spec, "path"_a,
                  "Reads and checks a spec file. Raises ooze.SceneError with every problem.")
      .def_static("from_json", &parse_dataset_spec, "text"_a, "origin"_a = "<string>",
                  "A spec from JSON text; origin names it in messages. Raises ooze.SceneError.")
      .def_readonly("name", &DatasetSpec::name, "The spec's name, else its file stem.")
      .def_readonly("origin", &DatasetSpec::origin, "Where it was read from.")
      .def_readonly("text", &DatasetSpec::text, "The spec's text, as a worker parses it again.")
      .def_readonly("frames", &DatasetSpec::frames, "Saved frames per trajectory.")
      .def_readonly("write_every", &DatasetSpec::write_every, "Steps between saved frames.")
      .def_readonly("dt", &DatasetSpec::dt, "Seconds between saved frames.")
      .def_readonly("seed", &DatasetSpec::seed, "The base seed.")
      .def_readonly("format", &DatasetSpec::format, "'lagrangebench' or 'gns'.")
      .def_readonly("boundary_particles", &DatasetSpec::boundary_particles,
                    "Whether walls, obstacles and bodies are sampled as particles.")
      .def_readonly("normalise", &DatasetSpec::normalise,
                    "Whether the domain is mapped into [0.1, 0.9]^2.")
      .def_readonly("material_property", &DatasetSpec::material_property,
                    "gns: whether each particle's density over water's is a third element.")
      .def_property_readonly(
          "material_densities",
          [](const DatasetSpec& s) {
            std::vector<float> d;
            for (const Material& mat : s.base.config.materials)
              d.push_back(mat.density);
            return d;
          },
          "Each material's density, kg/m^3, by index.")
      .def_readonly("material_types", &DatasetSpec::material_types,
                    "The graph-network particle type of each material, by index.")
      .def_property_readonly(
          "material_names",
          [](const DatasetSpec& s) {
            std::vector<std::string> names;
            for (const Material& mat : s.base.config.materials)
              names.push_back(mat.name);
            return names;
          },
          "Every material of the template, by index.")
      .def_property_readonly(
          "trajectories",
          [](const DatasetSpec& s) {
            py::dict d;
            for (const auto& [split, n] : s.trajectories)
              d[split_name(split)] = n;
            return d;
          },
          "How many trajectories each split has: {'train': ..., 'valid': ..., 'test': ...}.")
      .def_property_readonly(
          "gravity_changes",
          [](const DatasetSpec& s) {
            py::list out;
            for (const GravityChange& g : s.gravity_changes)
              out.append(py::make_tuple(g.time, py::make_tuple(g.gravity.x, g.gravity.y)));
            return out;
          },
          "The gravity schedule: (time, (gx, gy)) pairs, ascending.")
      .def_property_readonly(
          "domain",
          [](const DatasetSpec& s) {
            return py::make_tuple(s.base.config.settings.width, s.base.config.settings.height);
          },
          "The domain's (width, height), m.")
      .def_property_readonly(
          "spacing", [](const DatasetSpec& s) { return s.base.config.settings.spacing; },
          "The particle spacing, m.")
      .def_property_readonly(
          "h", [](const DatasetSpec& s) { return s.base.config.settings.h; },
          "The interaction radius, m: the datasets' connectivity radius.")
      .def(
          "trajectory_scene",
          [](const DatasetSpec& s, const std::string& split, int index) {
            if (index < 0) throw py::value_error("index must be >= 0");
            return trajectory_scene(s, split_of(split), index);
          },
          "split"_a, "index"_a,
          "The scene of one trajectory: the template with its random blocks and bodies, "
          "drawn from the stream of (seed, split, index).");

  m.def("_boundary_samples", &boundary_samples, "world"_a, "spacing"_a,
        "Boundary particles every `spacing`: 'fixed' (the walls and obstacles, m) and "
        "'bodies' (each body's outline in its own frame).");
}

}  // namespace ooze::python
