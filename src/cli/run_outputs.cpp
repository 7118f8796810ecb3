#include "cli/run_outputs.hpp"

#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace ooze::cli {

void write_report(const std::string& path, const World& world, const std::vector<int>& materials,
                  const RunSummary& summary) {
  std::ofstream out(path);
  out << app::run_report_json(world, materials, summary, 2) << "\n";
  out.flush();  // a full disk shows only when the buffer is written
  if (!out) throw std::runtime_error("--report " + path + ": cannot write");
}

StatsWriter::StatsWriter(const std::string& path, const World& world,
                         const std::vector<int>& materials)
    : out_(path), path_(path), materials_(materials) {
  out_ << "time,particles,kinetic_energy,max_speed,mean_density_error";
  for (int m : materials_) {
    const std::string& n = world.materials()[m].name;
    for (const char* col : {"count", "com_x", "com_y", "min_x", "max_x", "min_y", "max_y"})
      out_ << "," << n << "." << col;
  }
  for (const BodyState& b : world.bodies())
    for (const char* col : {"x", "y", "angle"})
      out_ << "," << b.def.name << "." << col;
  out_ << "\n";
}

void StatsWriter::finish() {
  out_.flush();  // a full disk shows only when the buffer is written
  if (!out_) throw std::runtime_error("--stats " + path_ + ": cannot write");
}

void StatsWriter::write_row(const World& world) {
  const WorldStats st = compute_stats(world, materials_);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.6f,%zu,%.9g,%.6g,%.6g", world.time(), st.particles,
                st.kinetic_energy, st.max_speed, st.density_error_mean);
  out_ << buf;
  for (const MaterialStats& m : st.materials) {
    std::snprintf(buf, sizeof buf, ",%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g", m.count,
                  m.center_of_mass.x, m.center_of_mass.y, m.min.x, m.max.x, m.min.y, m.max.y);
    out_ << buf;
  }
  for (const BodyState& b : world.bodies()) {
    std::snprintf(buf, sizeof buf, ",%.6g,%.6g,%.6g", b.position.x, b.position.y, b.angle);
    out_ << buf;
  }
  out_ << "\n";
}

void write_particle_dump(const std::string& path, const World& world) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  const std::vector<float> rho = kernel_densities(world);
  const float rho0 = world.rest_kernel_density();
  out << "id,material,x,y,vx,vy,density\n";
  char buf[256];
  for (size_t i = 0; i < world.particle_count(); ++i) {
    const int m = world.material_index()[i];
    // density in kg/m^3: the material's rest density scaled by rho / rho0.
    std::snprintf(buf, sizeof buf, "%u,%s,%.7g,%.7g,%.7g,%.7g,%.6g\n", world.id()[i],
                  world.materials()[m].name.c_str(), world.x()[i], world.y()[i], world.vx()[i],
                  world.vy()[i], world.materials()[m].density * rho[i] / rho0);
    out << buf;
  }
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + path);
}

void write_body_dump(const std::string& path, const World& world) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "name,shape,density,dynamic,x,y,angle,vx,vy,angular_velocity,min_x,min_y,max_x,max_y\n";
  char buf[512];
  for (size_t k = 0; k < world.bodies().size(); ++k) {
    const BodyState& b = world.bodies()[k];
    Vec2 lo, hi;
    world.body_bounds(k, &lo, &hi);
    const char* shape = b.def.shape == BodyDef::Shape::kBox      ? "box"
                        : b.def.shape == BodyDef::Shape::kCircle ? "circle"
                                                                 : "polygon";
    std::snprintf(buf, sizeof buf,
                  "%s,%s,%g,%d,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g\n",
                  b.def.name.c_str(), shape, b.def.density, b.def.dynamic ? 1 : 0, b.position.x,
                  b.position.y, b.angle, b.linear_velocity.x, b.linear_velocity.y,
                  b.angular_velocity, lo.x, lo.y, hi.x, hi.y);
    out << buf;
  }
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + path);
}

Progress::Progress(double sim_seconds, bool quiet)
    : total_(sim_seconds), quiet_(quiet), tty_(isatty(fileno(stderr)) != 0) {
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::update(const World& world, bool force) {
  if (quiet_) return;
  if (steps_at_start_ < 0) steps_at_start_ = world.step_count();
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double done = total_ > 0 ? std::min(1.0, world.time() / total_) : 1.0;
  const double steps_per_s = elapsed > 0 ? (world.step_count() - steps_at_start_) / elapsed : 0;
  const double eta = done > 0 ? elapsed * (1 - done) / done : 0;
  if (tty_) {
    if (!force && std::chrono::duration<double>(now - last_).count() < 0.1) return;
    last_ = now;
    const int width = 30, filled = static_cast<int>(done * width);
    std::fprintf(
        stderr, "\r[%.*s%*s] %6.2f/%.2f s  %zu particles  %5.1f steps/s  %d substeps  ETA %4.0f s ",
        filled, "##############################", width - filled, "", world.time(), total_,
        world.particle_count(), steps_per_s, world.last_substeps(), eta);
    std::fflush(stderr);
    return;
  }
  const int decile = static_cast<int>(done * 10);
  if (decile == last_decile_ && !force) return;
  last_decile_ = decile;
  std::fprintf(stderr,
               "progress: %3d%%  sim %.2f/%.2f s  %zu particles  %.1f steps/s  ETA %.0f s\n",
               decile * 10, world.time(), total_, world.particle_count(), steps_per_s, eta);
}

void Progress::finish() {
  if (!quiet_ && tty_) std::fprintf(stderr, "\n");
}

}  // namespace ooze::cli
