// The OpenGL 3.3 (and WebGL2) renderer (docs/ARCHITECTURE.md section 1). It draws a Snapshot into
// the framebuffer that is bound when draw() is called: the window's, or an off-screen one for `ooze
// render`. It knows no window system.
//
// The liquid surface: every particle is splatted as a point sprite with the
// radial weight w = (1 - (r/R)^2)^2 into a float buffer that accumulates
// (sum w c, sum w), with c the particle's colour (its material's, whiter as it
// moves faster, or its density on the colour scale). A full-screen pass then
// thresholds sum w into a smooth surface with an antialiased edge and a lighter
// rim, and divides out the weights, so fluids blend where they meet.
#pragma once

#include "render/gl.hpp"

#include <vector>

#include "render/snapshot.hpp"

namespace ooze::render {

struct ViewOptions {
  bool surface = true;       // the smooth liquid
  bool particles = false;    // each particle as a dot
  bool density = false;      // colour by rho / rho0 (needs Snapshot::density_ratio)
  bool velocity = false;     // arrows on a regular grid
  bool springs = false;      // needs Snapshot::spring_ends
  bool grid = false;         // the neighbour grid (cells of h)
  float white_speed = 5.0f;  // m/s at which a particle's colour is white
  float density_low = 0.9f, density_high = 1.1f;  // rho / rho0 at the ends of the colour scale
};

// The pixel rectangle the domain is fitted into (origin top-left, like the mouse).
struct Region {
  int x = 0, y = 0, width = 1, height = 1;
};

class Renderer {
 public:
  Renderer();  // needs a current OpenGL 3.3 core context
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  void draw(const Snapshot& snapshot, const ViewOptions& view, int framebuffer_width,
            int framebuffer_height, Region region);

  // The mapping of the last draw, for input and overlays. Pixels from the top-left.
  Vec2 to_world(float pixel_x, float pixel_y) const;
  Vec2 to_pixels(Vec2 world) const;
  float pixels_per_metre() const { return pixels_per_metre_; }
  // The velocity view's scale: an arrow one grid cell long means this speed (m/s).
  float arrow_reference_speed() const { return arrow_reference_speed_; }
  float arrow_cell_pixels() const { return arrow_cell_ * pixels_per_metre_; }

 private:
  struct Vertex {
    float x, y, r, g, b, a;
  };
  void ensure_field(int width, int height);
  void draw_flat(GLenum mode, const std::vector<Vertex>& vertices);
  void splat(const Snapshot& s, const ViewOptions& view);
  void composite();
  void dots(const Snapshot& s, const ViewOptions& view);
  void shapes(const Snapshot& s);
  void arrows(const Snapshot& s);
  void lines(const Snapshot& s, const ViewOptions& view);
  Rgb particle_color(const Snapshot& s, const ViewOptions& view, size_t i) const;

  GLuint vao_ = 0, vbo_ = 0;
  GLuint flat_program_ = 0, splat_program_ = 0, composite_program_ = 0;
  GLuint field_fbo_ = 0, field_texture_ = 0;
  int field_width_ = 0, field_height_ = 0;
  int fb_width_ = 1, fb_height_ = 1;
  float pixels_per_metre_ = 1;
  Vec2 origin_px_;  // pixel position (from bottom-left) of world (0, 0)
  float arrow_reference_speed_ = 1, arrow_cell_ = 0.1f;
  std::vector<Vertex> scratch_;
};

}  // namespace ooze::render
