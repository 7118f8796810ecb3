#include "app/status_file.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace ooze::app {

StatusFile::StatusFile(const std::string& path) : enabled_(!path.empty()) {
  if (!enabled_) return;
  out_.open(path, std::ios::trunc);
  if (!out_) throw std::runtime_error("--status-file " + path + ": cannot open for writing");
}

void StatusFile::write(const StatusLine& s) {
  if (!enabled_) return;
  nlohmann::json j;
  j["event"] = s.event;
  j["time"] = s.time;
  j["sim_time"] = s.sim_time;
  j["fps"] = s.fps;
  j["particles"] = s.particles;
  j["bodies"] = s.bodies;
  j["gravity"] = {s.gravity.x, s.gravity.y};
  j["paused"] = s.paused;
  j["material"] = s.material;
  j["views"] = s.views;
  j["tool"] = s.tool;
  j["last_action"] = s.last_action;
  j["panel_message"] = s.panel_message;
  j["scene"] = s.scene;
  j["screenshot"] = s.screenshot.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.screenshot);
  out_ << j.dump() << "\n";
  out_.flush();
}

}  // namespace ooze::app
