// ooze run --export DIR: the simulation's frames as files that ParaView,
// Blender and Houdini open (README, "Open it in ParaView / Blender").
//   vtu: DIR/frame_NNNNNN.vtu (VTK XML UnstructuredGrid, binary appended
//        data) with bodies_NNNNNN.vtu (polygons) when there are bodies, and
//        DIR/ooze.pvd, the collection with each frame's simulated time;
//   ply: DIR/frame_NNNNNN.ply, binary little-endian point clouds;
//   csv: DIR/particles_NNNNNN.csv and bodies_NNNNNN.csv (what --dump wrote).
// Every format carries per particle: id, material, velocity, density, speed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ooze/world.hpp"

namespace ooze::cli {

enum class ExportFormat { kVtu, kPly, kCsv };
// Where the simulation's (x, y) go: the xy plane, or xz (Blender is Z-up).
enum class ExportPlane { kXY, kXZ };

struct ExportOptions {
  std::string dir;
  ExportFormat format = ExportFormat::kVtu;
  ExportPlane plane = ExportPlane::kXY;
  double fps = 60;       // frames per simulated second
  bool springs = false;  // vtu: also springs_NNNNNN.vtu, each spring a line
};

// Parses "vtu", "ply", "csv"; false for anything else.
bool parse_export_format(const std::string& text, ExportFormat* format);
bool parse_export_plane(const std::string& text, ExportPlane* plane);

class FrameExporter {
 public:
  // Creates DIR and checks that a file can be written in it: throws
  // std::runtime_error naming DIR before any simulation runs.
  explicit FrameExporter(ExportOptions options);
  // Writes the frame when one is due at the world's time; returns whether it did.
  bool maybe_write(const World& world);
  // Writes ooze.pvd (vtu). Safe to call more than once.
  void finish() const;
  int frames() const { return static_cast<int>(times_.size()); }
  double seconds() const { return seconds_; }  // wall time spent writing

 private:
  void write(const World& world);

  ExportOptions options_;
  double first_time_ = 0;      // the first frame's simulated time
  int64_t due_ = 0;            // frame due_ is due at first_time_ + due_ / fps
  std::vector<double> times_;  // each frame's simulated time
  std::vector<bool> parts_;    // whether the frame has a bodies file
  double seconds_ = 0;
};

}  // namespace ooze::cli
