// An OpenGL 3.3 core context with no window and no display, for `ooze render`:
// EGL on Mesa's surfaceless platform (software llvmpipe when there is no GPU),
// falling back to EGL's default display.
#pragma once

#include <memory>
#include <string>

namespace ooze::render {

class HeadlessContext {
 public:
  // Makes the context current on success; on failure returns null and says why.
  static std::unique_ptr<HeadlessContext> create(std::string* error);
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

 private:
  HeadlessContext() = default;
  void* display_ = nullptr;
  void* context_ = nullptr;
};

}  // namespace ooze::render
