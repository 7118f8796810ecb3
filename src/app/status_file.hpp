// The sandbox's status file (`ooze view --status-file FILE`): one JSON object
// per line, once a second and after each input handled, so that scripts and
// tests can drive the app and see what it did.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "ooze/vec2.hpp"

namespace ooze::app {

struct StatusLine {
  std::string event;  // "tick" or "input"
  double time = 0, sim_time = 0, fps = 0;
  size_t particles = 0, bodies = 0;
  Vec2 gravity;
  bool paused = false;
  std::string material, tool, last_action, scene, screenshot;
  std::string panel_message;  // the panel's last outcome (a refused value, a save)
  std::vector<std::string> views;
};

class StatusFile {
 public:
  // An empty path writes nothing. Throws std::runtime_error when it cannot be opened.
  explicit StatusFile(const std::string& path);
  void write(const StatusLine& line);

 private:
  std::ofstream out_;
  bool enabled_;
};

}  // namespace ooze::app
