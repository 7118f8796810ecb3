#include "cli/frame_export.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cli/run_outputs.hpp"
#include "ooze/stats.hpp"
#include "render/snapshot.hpp"

namespace ooze::cli {

namespace {

static_assert(sizeof(float) == 4 && sizeof(uint32_t) == 4, "the formats store 32-bit words");

bool little_endian() {
  const uint32_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// What every format carries per particle, in the export's plane.
struct FrameData {
  std::vector<float> points;    // 3 per particle
  std::vector<float> velocity;  // 3 per particle
  std::vector<uint32_t> id;
  std::vector<int32_t> material;
  std::vector<float> density;               // kg/m^3: the material's, scaled by rho / rho0
  std::vector<float> speed;                 // m/s
  std::vector<std::string> material_names;  // what material indexes
};

void put(std::vector<float>& out, ExportPlane plane, float a, float b) {
  if (plane == ExportPlane::kXY) {
    out.insert(out.end(), {a, b, 0.0f});
  } else {
    out.insert(out.end(), {a, 0.0f, b});
  }
}

FrameData frame_data(const World& world, ExportPlane plane) {
  FrameData f;
  const size_t n = world.particle_count();
  f.density = mass_densities(world);
  for (const Material& m : world.materials())
    f.material_names.push_back(m.name);
  f.points.reserve(3 * n);
  f.velocity.reserve(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const int m = world.material_index()[i];
    put(f.points, plane, world.x()[i], world.y()[i]);
    put(f.velocity, plane, world.vx()[i], world.vy()[i]);
    f.id.push_back(world.id()[i]);
    f.material.push_back(m);
    f.speed.push_back(std::sqrt(world.vx()[i] * world.vx()[i] + world.vy()[i] * world.vy()[i]));
  }
  return f;
}

// A VTK XML UnstructuredGrid whose arrays follow the XML as one raw appended
// block, each behind its byte count (header_type UInt64), as VTK's own writer
// does. The arrays are streamed from the caller's memory, never copied.
class VtuFile {
 public:
  void point_array(const char* name, const char* type, int components, const void* data,
                   size_t bytes) {
    point_data_.push_back({name, type, components, data, bytes});
  }
  void cell_names(const std::vector<std::string>& names) {
    cell_data_ = "        " + string_array("name", names) + "\n";
  }
  // ParaView's convention for a file's own simulated time. (Strings stay out
  // of the particles' file: meshio reads no string arrays.)
  void time_value(double time) {
    char tag[200];
    std::snprintf(tag, sizeof tag,
                  "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" "
                  "NumberOfTuples=\"1\" format=\"ascii\">%.17g</DataArray>\n    </FieldData>\n",
                  time);
    field_data_ = tag;
  }
  void write(const std::string& path, const std::vector<float>& points,
             const std::vector<int32_t>& connectivity, const std::vector<int32_t>& offsets,
             const std::vector<uint8_t>& types) const;

 private:
  struct Array {
    const char* name;  // nullptr for the points
    const char* type;
    int components;
    const void* data;
    size_t bytes;
  };

  // VTK's XML string arrays: each string as its character codes, ending in 0.
  static std::string string_array(const char* name, const std::vector<std::string>& values) {
    std::ostringstream codes;
    for (const std::string& v : values) {
      for (const unsigned char c : v)
        codes << static_cast<int>(c) << ' ';
      codes << "0 ";
    }
    return std::string("<DataArray type=\"String\" Name=\"") + name + "\" NumberOfTuples=\"" +
           std::to_string(values.size()) + "\" format=\"ascii\">" + codes.str() + "</DataArray>";
  }
  // The arrays' tags, each with the offset its data will have in the block.
  static std::string tags(const std::vector<Array>& arrays, uint64_t* offset) {
    std::string text;
    for (const Array& a : arrays) {
      char tag[256];
      std::snprintf(tag, sizeof tag,
                    "        <DataArray type=\"%s\"%s%s%s NumberOfComponents=\"%d\" "
                    "format=\"appended\" offset=\"%llu\"/>\n",
                    a.type, a.name ? " Name=\"" : "", a.name ? a.name : "", a.name ? "\"" : "",
                    a.components, static_cast<unsigned long long>(*offset));
      text += tag;
      *offset += sizeof(uint64_t) + a.bytes;
    }
    return text;
  }

  std::string field_data_, cell_data_;
  std::vector<Array> point_data_;
};

void VtuFile::write(const std::string& path, const std::vector<float>& points,
                    const std::vector<int32_t>& connectivity, const std::vector<int32_t>& offsets,
                    const std::vector<uint8_t>& types) const {
  const std::vector<Array> point_list = {
      {nullptr, "Float32", 3, points.data(), points.size() * sizeof(float)}};
  const std::vector<Array> cells = {
      {"connectivity", "Int32", 1, connectivity.data(), connectivity.size() * sizeof(int32_t)},
      {"offsets", "Int32", 1, offsets.data(), offsets.size() * sizeof(int32_t)},
      {"types", "UInt8", 1, types.data(), types.size()}};
  // The block holds the point data, then the points, then the cells.
  uint64_t offset = 0;
  const std::string point_tags = tags(point_data_, &offset);
  const std::string points_tag = tags(point_list, &offset);
  const std::string cell_tags = tags(cells, &offset);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << field_data_ << "    <Piece NumberOfPoints=\"" << points.size() / 3 << "\" NumberOfCells=\""
      << types.size() << "\">\n"
      << "      <PointData>\n"
      << point_tags << "      </PointData>\n"
      << "      <CellData>\n"
      << cell_data_ << "      </CellData>\n"
      << "      <Points>\n"
      << points_tag << "      </Points>\n"
      << "      <Cells>\n"
      << cell_tags << "      </Cells>\n"
      << "    </Piece>\n"
      << "  </UnstructuredGrid>\n"
      << "  <AppendedData encoding=\"raw\">\n   _";
  for (const std::vector<Array>* list : {&point_data_, &point_list, &cells})
    for (const Array& a : *list) {
      const uint64_t count = a.bytes;
      out.write(reinterpret_cast<const char*>(&count), sizeof count);
      out.write(static_cast<const char*>(a.data), static_cast<std::streamsize>(a.bytes));
    }
  out << "\n  </AppendedData>\n</VTKFile>\n";
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + path);
}

constexpr uint8_t kVtkVertex = 1, kVtkLine = 3, kVtkPolygon = 7;

// The particles, each a vertex cell, with their attributes.
void write_particles_vtu(const std::string& path, const FrameData& f, double time) {
  VtuFile vtu;
  vtu.time_value(time);
  const size_t n = f.id.size();
  vtu.point_array("id", "UInt32", 1, f.id.data(), n * 4);
  vtu.point_array("material", "Int32", 1, f.material.data(), n * 4);
  vtu.point_array("velocity", "Float32", 3, f.velocity.data(), n * 12);
  vtu.point_array("density", "Float32", 1, f.density.data(), n * 4);
  vtu.point_array("speed", "Float32", 1, f.speed.data(), n * 4);
  std::vector<int32_t> connectivity(n), offsets(n);
  for (size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<int32_t>(i);
    offsets[i] = static_cast<int32_t>(i + 1);
  }
  vtu.write(path, f.points, connectivity, offsets, std::vector<uint8_t>(n, kVtkVertex));
}

// The bodies' outlines as polygons, each with the body's name.
void write_bodies_vtu(const std::string& path, const World& world, ExportPlane plane) {
  const std::vector<render::ShapeOutline> outlines = render::body_outlines(world);
  std::vector<float> points;
  std::vector<int32_t> connectivity, offsets;
  std::vector<std::string> names;
  for (size_t k = 0; k < outlines.size(); ++k) {
    for (const Vec2 p : outlines[k].points) {
      connectivity.push_back(static_cast<int32_t>(points.size() / 3));
      put(points, plane, p.x, p.y);
    }
    offsets.push_back(static_cast<int32_t>(connectivity.size()));
    names.push_back(world.bodies()[k].def.name);
  }
  VtuFile vtu;
  vtu.cell_names(names);
  vtu.write(path, points, connectivity, offsets, std::vector<uint8_t>(names.size(), kVtkPolygon));
}

// The springs, each a line between its two particles.
void write_springs_vtu(const std::string& path, const World& world, ExportPlane plane) {
  std::vector<float> points;
  std::vector<int32_t> connectivity, offsets;
  for (const Vec2 p : render::spring_end_points(world)) {
    connectivity.push_back(static_cast<int32_t>(points.size() / 3));
    put(points, plane, p.x, p.y);
    if (connectivity.size() % 2 == 0) offsets.push_back(static_cast<int32_t>(connectivity.size()));
  }
  VtuFile vtu;
  vtu.write(path, points, connectivity, offsets, std::vector<uint8_t>(offsets.size(), kVtkLine));
}

// A binary little-endian PLY point cloud with the same attributes.
void write_ply(const std::string& path, const FrameData& f, double time) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  const size_t n = f.id.size();
  char comment[64];
  std::snprintf(comment, sizeof comment, "comment ooze time %.17g\n", time);
  out << "ply\nformat binary_little_endian 1.0\n" << comment;
  for (size_t k = 0; k < f.material_names.size(); ++k)
    out << "comment ooze material " << k << " " << f.material_names[k] << "\n";
  out << "element vertex " << n << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property uint id\nproperty int material\n"
      << "property float vx\nproperty float vy\nproperty float vz\n"
      << "property float density\nproperty float speed\nend_header\n";
  std::vector<char> record(10 * 4);
  for (size_t i = 0; i < n; ++i) {
    char* r = record.data();
    std::memcpy(r, &f.points[3 * i], 12);
    std::memcpy(r + 12, &f.id[i], 4);
    std::memcpy(r + 16, &f.material[i], 4);
    std::memcpy(r + 20, &f.velocity[3 * i], 12);
    std::memcpy(r + 32, &f.density[i], 4);
    std::memcpy(r + 36, &f.speed[i], 4);
    out.write(r, static_cast<std::streamsize>(record.size()));
  }
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string numbered(const std::string& dir, const char* stem, int index, const char* ext) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%06d.%s", stem, index, ext);
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace

bool parse_export_format(const std::string& text, ExportFormat* format) {
  if (text == "vtu")
    *format = ExportFormat::kVtu;
  else if (text == "ply")
    *format = ExportFormat::kPly;
  else if (text == "csv")
    *format = ExportFormat::kCsv;
  else
    return false;
  return true;
}

bool parse_export_plane(const std::string& text, ExportPlane* plane) {
  if (text == "xy")
    *plane = ExportPlane::kXY;
  else if (text == "xz")
    *plane = ExportPlane::kXZ;
  else
    return false;
  return true;
}

// DIR/materials.json: the names that the attribute "material" indexes.
void write_material_names(const std::string& dir, const World& world) {
  const std::string path = (std::filesystem::path(dir) / "materials.json").string();
  std::ofstream out(path);
  out << "{\"materials\": [";
  for (size_t k = 0; k < world.materials().size(); ++k)
    out << (k ? ", " : "") << '"' << world.materials()[k].name << '"';
  out << "]}\n";
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + path);
}

FrameExporter::FrameExporter(ExportOptions options) : options_(std::move(options)) {
  if (!little_endian()) throw std::runtime_error("the export formats are written little-endian");
  std::error_code ec;
  std::filesystem::create_directories(options_.dir, ec);
  if (ec) throw std::runtime_error(options_.dir + ": " + ec.message());
  // A file written and removed now, so that an unwritable directory is
  // found before the run, not an hour into it.
  const std::string probe = (std::filesystem::path(options_.dir) / ".ooze_export_probe").string();
  {
    std::ofstream out(probe);
    out << "probe\n";
    out.flush();
    if (!out) throw std::runtime_error(options_.dir + ": cannot write files there");
  }
  std::filesystem::remove(probe, ec);
}

bool FrameExporter::maybe_write(const World& world) {
  if (times_.empty() && due_ == 0) first_time_ = world.time();
  if (world.time() + 1e-9 < first_time_ + due_ / options_.fps) return false;
  const auto start = std::chrono::steady_clock::now();
  write(world);
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The frames are the simulation's own: frame k is the first step at or
  // after first + k / fps, with k counted, not summed, so it never drifts.
  while (first_time_ + due_ / options_.fps <= world.time() + 1e-9)
    ++due_;
  return true;
}

void FrameExporter::write(const World& world) {
  const int index = frames();
  const std::string& dir = options_.dir;
  if (index == 0 && options_.format != ExportFormat::kCsv) write_material_names(dir, world);
  if (options_.format == ExportFormat::kCsv) {
    write_particle_dump(numbered(dir, "particles", index, "csv"), world);
    if (!world.bodies().empty()) write_body_dump(numbered(dir, "bodies", index, "csv"), world);
  } else {
    const FrameData f = frame_data(world, options_.plane);
    if (options_.format == ExportFormat::kPly) {
      write_ply(numbered(dir, "frame", index, "ply"), f, world.time());
    } else {
      write_particles_vtu(numbered(dir, "frame", index, "vtu"), f, world.time());
      if (!world.bodies().empty())
        write_bodies_vtu(numbered(dir, "bodies", index, "vtu"), world, options_.plane);
      if (options_.springs)
        write_springs_vtu(numbered(dir, "springs", index, "vtu"), world, options_.plane);
    }
  }
  times_.push_back(world.time());
  parts_.push_back(!world.bodies().empty());
}

// ParaView's collection: every frame's files with its simulated time, the
// particles, bodies and springs as parts 0, 1 and 2.
void FrameExporter::finish() const {
  if (options_.format != ExportFormat::kVtu) return;
  const std::string path = (std::filesystem::path(options_.dir) / "ooze.pvd").string();
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  char line[256];
  for (size_t k = 0; k < times_.size(); ++k) {
    const int index = static_cast<int>(k);
    auto entry = [&](int part, const char* stem) {
      std::snprintf(line, sizeof line,
                    "    <DataSet timestep=\"%.17g\" part=\"%d\" file=\"%s_%06d.vtu\"/>\n",
                    times_[k], part, stem, index);
      out << line;
    };
    entry(0, "frame");
    if (parts_[k]) entry(1, "bodies");
    if (options_.springs) entry(2, "springs");
  }
  out << "  </Collection>\n</VTKFile>\n";
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace ooze::cli
