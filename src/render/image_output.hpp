// Frames out of OpenGL: an off-screen framebuffer to draw into, reading pixels
// back top-down, PNG files (stb_image_write) and MP4 video through the ffmpeg
// program (raw RGBA frames on its standard input).
#pragma once

#include <epoxy/gl.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace ooze::render {

class OffscreenTarget {
 public:
  OffscreenTarget(int width, int height);
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;
  void bind() const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  GLuint fbo_ = 0, color_ = 0;
};

// RGBA, rows top to bottom, from the bound read framebuffer.
std::vector<uint8_t> read_pixels(int width, int height);

// Throws std::runtime_error naming the file when it cannot be written.
void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba);

class VideoWriter {
 public:
  // Starts ffmpeg; throws std::runtime_error when it cannot.
  VideoWriter(const std::string& path, int width, int height, int fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  void add_frame(const std::vector<uint8_t>& rgba);  // throws if ffmpeg went away
  // Waits for ffmpeg; throws when it failed.
  void finish();
  int frames() const { return frames_; }

 private:
  std::string path_;
  int width_, height_, frames_ = 0;
  FILE* pipe_ = nullptr;
};

// Whether the ffmpeg program can be run.
bool ffmpeg_available();

}  // namespace ooze::render
