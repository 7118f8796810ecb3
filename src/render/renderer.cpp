#include "render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "render/colormap.hpp"
#include "render/gl_program.hpp"

namespace ooze::render {

namespace {

// World coordinates to clip space: ndc = (origin + x * ppm) / size * 2 - 1.
const char* kFlatVertex = R"(layout(location = 0) in vec2 position;
layout(location = 1) in vec4 color;
uniform vec2 origin;
uniform float ppm;
uniform vec2 framebuffer;
uniform float point_size;
out vec4 v_color;
void main() {
  gl_Position = vec4((origin + position * ppm) / framebuffer * 2.0 - 1.0, 0.0, 1.0);
  gl_PointSize = point_size;
  v_color = color;
})";

const char* kFlatFragment = R"(in vec4 v_color;
uniform bool round_points;
out vec4 fragment;
void main() {
  if (round_points && length(gl_PointCoord * 2.0 - 1.0) > 1.0) discard;
  fragment = v_color;
})";

// Splat: w = (1 - r^2)^2 over the sprite's disc; accumulates (w c, w) additively.
const char* kSplatFragment = R"(in vec4 v_color;
out vec4 fragment;
void main() {
  vec2 d = gl_PointCoord * 2.0 - 1.0;
  float r2 = dot(d, d);
  if (r2 >= 1.0) discard;
  float w = (1.0 - r2) * (1.0 - r2);
  fragment = vec4(v_color.rgb * w, w);
})";

// A full-screen triangle.
const char* kCompositeVertex = R"(out vec2 uv;
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  uv = p * 0.5 + 0.5;
  gl_Position = vec4(p, 0.0, 1.0);
})";

// The surface is where the splatted weight crosses `threshold`; smoothstep
// gives an antialiased edge a pixel or two wide, a band just inside it is
// lighter (the meniscus highlight), and the colour darkens slightly with depth.
const char* kCompositeFragment = R"(in vec2 uv;
uniform sampler2D field;
uniform float threshold;
uniform float edge_width;
out vec4 fragment;
void main() {
  vec4 f = texture(field, uv);
  float w = f.a;
  if (w < threshold * 0.5) discard;
  vec3 color = f.rgb / max(w, 1e-6);
  float inside = smoothstep(threshold - edge_width, threshold + edge_width, w);
  float rim = 1.0 - smoothstep(threshold, threshold * 2.2, w);
  color = mix(color, min(color * 1.3 + 0.18, vec3(1.0)), 0.75 * rim);
  color *= mix(1.0, 0.82, smoothstep(threshold * 2.0, threshold * 7.0, w));
  fragment = vec4(color, inside);
})";

constexpr float kSplatRadiusSpacings = 2.0f;  // sprite radius R, in particle spacings
constexpr float kThreshold = 0.55f;           // an isolated drop shows a disc of radius 0.5 R
const Rgb kBodyColor{0.78f, 0.55f, 0.30f}, kStaticColor{0.45f, 0.47f, 0.52f};

float nice_speed_at_least(float v) {
  for (float base = 0.1f;; base *= 10)
    for (float m : {1.0f, 2.0f, 5.0f})
      if (m * base >= v) return m * base;
}

}  // namespace

Renderer::Renderer() {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, r)));
  glBindVertexArray(0);
  flat_program_ = link_program("flat", kFlatVertex, kFlatFragment);
  splat_program_ = link_program("splat", kFlatVertex, kSplatFragment);
  composite_program_ = link_program("composite", kCompositeVertex, kCompositeFragment);
}

Renderer::~Renderer() {
  glDeleteProgram(flat_program_);
  glDeleteProgram(splat_program_);
  glDeleteProgram(composite_program_);
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
  if (field_fbo_) glDeleteFramebuffers(1, &field_fbo_);
  if (field_texture_) glDeleteTextures(1, &field_texture_);
}

Vec2 Renderer::to_world(float pixel_x, float pixel_y) const {
  const float from_bottom = static_cast<float>(fb_height_) - pixel_y;
  return {(pixel_x - origin_px_.x) / pixels_per_metre_,
          (from_bottom - origin_px_.y) / pixels_per_metre_};
}

Vec2 Renderer::to_pixels(Vec2 world) const {
  return {origin_px_.x + world.x * pixels_per_metre_,
          static_cast<float>(fb_height_) - (origin_px_.y + world.y * pixels_per_metre_)};
}

void Renderer::ensure_field(int width, int height) {
  if (field_fbo_ && width == field_width_ && height == field_height_) return;
  if (!field_fbo_) {
    glGenFramebuffers(1, &field_fbo_);
    glGenTextures(1, &field_texture_);
  }
  glBindTexture(GL_TEXTURE_2D, field_texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  // Bound for drawing only: the caller's read framebuffer, from which the
  // frame is read back, stays as it was.
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, field_fbo_);
  glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, field_texture_,
                         0);
  field_width_ = width;
  field_height_ = height;
}

void Renderer::draw_flat(GLenum mode, const std::vector<Vertex>& vertices) {
  if (vertices.empty()) return;
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
               vertices.data(), GL_STREAM_DRAW);
  glDrawArrays(mode, 0, static_cast<GLsizei>(vertices.size()));
}

Rgb Renderer::particle_color(const Snapshot& s, const ViewOptions& view, size_t i) const {
  if (view.density && i < s.density_ratio.size())
    return viridis((s.density_ratio[i] - view.density_low) /
                   (view.density_high - view.density_low));
  const Rgb base = s.material_colors[s.material[i]];
  // Whiter as it moves faster: foam and spray (the seed's look).
  const float speed = std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
  const float t = std::clamp(speed / view.white_speed, 0.0f, 1.0f) * 0.85f;
  return {base.r + (1 - base.r) * t, base.g + (1 - base.g) * t, base.b + (1 - base.b) * t};
}

void Renderer::draw(const Snapshot& s, const ViewOptions& view, int framebuffer_width,
                    int framebuffer_height, Region region) {
  fb_width_ = std::max(1, framebuffer_width);
  fb_height_ = std::max(1, framebuffer_height);
  pixels_per_metre_ = std::max(1e-3f, std::min(region.width / s.width, region.height / s.height));
  const float used_w = s.width * pixels_per_metre_, used_h = s.height * pixels_per_metre_;
  origin_px_ = {region.x + 0.5f * (region.width - used_w),
                static_cast<float>(fb_height_) - (region.y + 0.5f * (region.height + used_h))};

  GLint target = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
#if !defined(__EMSCRIPTEN__)
  glEnable(GL_PROGRAM_POINT_SIZE);  // always on in OpenGL ES
#endif
  glViewport(0, 0, fb_width_, fb_height_);
  glClearColor(0.078f, 0.086f, 0.11f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  for (GLuint program : {flat_program_}) {
    glUseProgram(program);
    glUniform2f(glGetUniformLocation(program, "origin"), origin_px_.x, origin_px_.y);
    glUniform1f(glGetUniformLocation(program, "ppm"), pixels_per_metre_);
    glUniform2f(glGetUniformLocation(program, "framebuffer"), static_cast<float>(fb_width_),
                static_cast<float>(fb_height_));
  }

  // The tank: a slightly lighter domain on the background.
  scratch_.clear();
  const Rgb tank{0.11f, 0.12f, 0.15f};
  for (const Vec2 p : {Vec2{0, 0}, Vec2{s.width, 0}, Vec2{s.width, s.height}, Vec2{0, 0},
                       Vec2{s.width, s.height}, Vec2{0, s.height}})
    scratch_.push_back({p.x, p.y, tank.r, tank.g, tank.b, 1});
  glUseProgram(flat_program_);
  glUniform1i(glGetUniformLocation(flat_program_, "round_points"), 0);
  draw_flat(GL_TRIANGLES, scratch_);

  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  if (view.grid) {
    scratch_.clear();
    for (float x = 0; x <= s.width + 1e-4f; x += s.h)
      for (const float y : {0.0f, s.height})
        scratch_.push_back({x, y, 0.6f, 0.6f, 0.7f, 0.18f});
    for (float y = 0; y <= s.height + 1e-4f; y += s.h)
      for (const float x : {0.0f, s.width})
        scratch_.push_back({x, y, 0.6f, 0.6f, 0.7f, 0.18f});
    draw_flat(GL_LINES, scratch_);
  }

  if (view.surface && s.particle_count() > 0) {
    splat(s, view);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(target));
    glViewport(0, 0, fb_width_, fb_height_);
    composite();
  }
  if (view.particles || (!view.surface && s.particle_count() > 0)) dots(s, view);
  lines(s, view);
  shapes(s);
  if (view.velocity) arrows(s);
  glDisable(GL_BLEND);
  glUseProgram(0);
  glBindVertexArray(0);
}

void Renderer::splat(const Snapshot& s, const ViewOptions& view) {
  // The field is smooth, so half the resolution is enough, and a quarter of
  // the fragments keeps software OpenGL (llvmpipe) interactive.
  const int fw = std::max(1, fb_width_ / 2), fh = std::max(1, fb_height_ / 2);
  const float sx = static_cast<float>(fw) / fb_width_, sy = static_cast<float>(fh) / fb_height_;
  ensure_field(fw, fh);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, field_fbo_);
  glViewport(0, 0, fw, fh);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  glBlendFunc(GL_ONE, GL_ONE);
  scratch_.resize(s.particle_count());
  for (size_t i = 0; i < s.particle_count(); ++i) {
    const Rgb c = particle_color(s, view, i);
    scratch_[i] = {s.x[i], s.y[i], c.r, c.g, c.b, 1};
  }
  glUseProgram(splat_program_);
  // The same world-to-pixel mapping, scaled to the field: (origin + x ppm) s / (size s).
  glUniform2f(glGetUniformLocation(splat_program_, "origin"), origin_px_.x * sx, origin_px_.y * sy);
  glUniform1f(glGetUniformLocation(splat_program_, "ppm"), pixels_per_metre_ * sx);
  glUniform2f(glGetUniformLocation(splat_program_, "framebuffer"), static_cast<float>(fw),
              static_cast<float>(fh));
  glUniform1f(glGetUniformLocation(splat_program_, "point_size"),
              2.0f * kSplatRadiusSpacings * s.spacing * pixels_per_metre_ * sx);
  draw_flat(GL_POINTS, scratch_);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
}

void Renderer::composite() {
  glUseProgram(composite_program_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, field_texture_);
  glUniform1i(glGetUniformLocation(composite_program_, "field"), 0);
  glUniform1f(glGetUniformLocation(composite_program_, "threshold"), kThreshold);
  glUniform1f(glGetUniformLocation(composite_program_, "edge_width"), 0.12f);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
}

void Renderer::dots(const Snapshot& s, const ViewOptions& view) {
  scratch_.resize(s.particle_count());
  for (size_t i = 0; i < s.particle_count(); ++i) {
    Rgb c = particle_color(s, view, i);
    if (view.surface && !view.density)
      c = {c.r * 0.55f, c.g * 0.55f, c.b * 0.55f};  // on the surface
    scratch_[i] = {s.x[i], s.y[i], c.r, c.g, c.b, 1};
  }
  glUseProgram(flat_program_);
  glUniform1i(glGetUniformLocation(flat_program_, "round_points"), 1);
  glUniform1f(glGetUniformLocation(flat_program_, "point_size"),
              std::max(2.0f, 0.7f * s.spacing * pixels_per_metre_));
  draw_flat(GL_POINTS, scratch_);
  glUniform1i(glGetUniformLocation(flat_program_, "round_points"), 0);
}

void Renderer::lines(const Snapshot& s, const ViewOptions& view) {
  glUseProgram(flat_program_);
  if (view.springs && !s.spring_ends.empty()) {
    scratch_.clear();
    for (const Vec2 p : s.spring_ends)
      scratch_.push_back({p.x, p.y, 1.0f, 1.0f, 1.0f, 0.35f});
    draw_flat(GL_LINES, scratch_);
  }
}

void Renderer::shapes(const Snapshot& s) {
  glUseProgram(flat_program_);
  auto fill = [&](const ShapeOutline& o, Rgb c) {
    scratch_.clear();
    for (size_t k = 1; k + 1 < o.points.size(); ++k)
      for (const Vec2 p : {o.points[0], o.points[k], o.points[k + 1]})
        scratch_.push_back({p.x, p.y, c.r, c.g, c.b, 1});
    draw_flat(GL_TRIANGLES, scratch_);
    scratch_.clear();
    for (const Vec2 p : o.points)
      scratch_.push_back({p.x, p.y, c.r * 0.45f, c.g * 0.45f, c.b * 0.45f, 1});
    draw_flat(GL_LINE_LOOP, scratch_);
    scratch_.clear();
    for (const Vec2 p : {o.center, o.marker})
      scratch_.push_back({p.x, p.y, c.r * 0.45f, c.g * 0.45f, c.b * 0.45f, 1});
    draw_flat(GL_LINES, scratch_);
  };
  for (const ShapeOutline& o : s.obstacles)
    fill(o, kStaticColor);
  for (const ShapeOutline& o : s.bodies)
    fill(o, o.dynamic ? kBodyColor : kStaticColor);
}

void Renderer::arrows(const Snapshot& s) {
  // Sample the particles on a regular grid of about 40 columns: the mean
  // velocity of the particles in each cell.
  arrow_cell_ = std::max(2 * s.h, s.width / 40.0f);
  const int nx = std::max(1, static_cast<int>(s.width / arrow_cell_));
  const int ny = std::max(1, static_cast<int>(s.height / arrow_cell_));
  std::vector<float> sum_x(nx * ny, 0), sum_y(nx * ny, 0);
  std::vector<int> count(nx * ny, 0);
  for (size_t i = 0; i < s.particle_count(); ++i) {
    const int cx = std::clamp(static_cast<int>(s.x[i] / arrow_cell_), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>(s.y[i] / arrow_cell_), 0, ny - 1);
    sum_x[cy * nx + cx] += s.vx[i];
    sum_y[cy * nx + cx] += s.vy[i];
    ++count[cy * nx + cx];
  }
  float fastest = 0;
  for (int c = 0; c < nx * ny; ++c)
    if (count[c]) fastest = std::max(fastest, std::hypot(sum_x[c], sum_y[c]) / count[c]);
  arrow_reference_speed_ = nice_speed_at_least(std::max(fastest, 0.1f));
  const float scale = 0.95f * arrow_cell_ / arrow_reference_speed_;  // m per (m/s)
  scratch_.clear();
  for (int cy = 0; cy < ny; ++cy)
    for (int cx = 0; cx < nx; ++cx) {
      const int c = cy * nx + cx;
      if (!count[c]) continue;
      const Vec2 v{sum_x[c] / count[c], sum_y[c] / count[c]};
      const float speed = std::sqrt(dot(v, v));
      if (speed * scale < 0.05f * arrow_cell_) continue;
      const Rgb col = viridis(0.25f + 0.75f * speed / arrow_reference_speed_);
      const Vec2 tail{(cx + 0.5f) * arrow_cell_ - 0.5f * v.x * scale,
                      (cy + 0.5f) * arrow_cell_ - 0.5f * v.y * scale};
      const Vec2 head = tail + v * scale;
      const Vec2 back = v * (-0.3f * scale), side{-back.y * 0.5f, back.x * 0.5f};
      for (const Vec2 p : {tail, head, head, head + back + side, head, head + back - side})
        scratch_.push_back({p.x, p.y, col.r, col.g, col.b, 1});
    }
  glUseProgram(flat_program_);
  draw_flat(GL_LINES, scratch_);
}

}  // namespace ooze::render
