#include "services/sim/catch_map.h"

#include <atomic>
#include <cmath>
#include <mutex>
#include <numbers>
#include <thread>

#include "services/sim/cell.h"

namespace seek::sim {

namespace {
constexpr double kDegree = std::numbers::pi / 180;
}

CatchMapOptions socket_catch_map_options() {
  CatchMapOptions o;
  o.directions = {0, 90, 180, 270};
  o.offsets = {0, 0.0005, 0.001, 0.0015, 0.002, 0.003, 0.004};
  o.angles = {0, 3, 6, 9};
  o.speeds = {0.002, 0.005, 0.01};
  o.forces = {10};
  o.stiffnesses = {300};
  o.feed_forward = {false};
  o.chord = 0.012;
  o.run_up = 0.0005;
  o.passes = 3;
  return o;
}

bool catch_pass(SimulationCell& cell, const CatchMapOptions& o, double offset, double speed,
                double force, double stiffness, bool feed_forward, double direction, double run_up,
                double angle) {
  const Scene& scene = cell.scene();
  const Eigen::Vector2d along(std::cos(direction), std::sin(direction));
  const Eigen::Vector2d across(-along.y(), along.x());
  const Eigen::Vector2d start =
      scene.hole.head<2>() - along * (o.chord / 2 + run_up) + across * offset;
  const double period = 0.001;
  const double rz = scene.hole[2] + angle;
  cell.reset(ToolVector(start.x(), start.y(), 0, rz));

  // Stiffness along and across the chord, on the controller's diagonal axes (as the agent
  // projects it: search_controller.h).
  ImpedanceTarget target;
  const double extra = o.stiffness_along - stiffness;
  target.stiffness = {stiffness + extra * along.x() * along.x(),
                      stiffness + extra * along.y() * along.y(), o.stiffness_z, o.stiffness_rz};
  target.damping_ratio = {0.7, 0.7, 0.7, 0.7};
  target.setpoint = ToolVector(start.x(), start.y(), -force / o.stiffness_z, rz);
  if (feed_forward) target.added_wrench.head<2>() = along * (o.friction * force);

  const double travel = (o.chord + run_up) / speed;
  double deep = 0;
  for (double t = 0; t < travel + o.dwell; t += period) {
    const double s = std::min(t, travel) * speed;
    target.setpoint.head<2>() = start + along * s;
    cell.step(target, period);
    deep = -cell.pose()[2] >= scene.engagement_depth ? deep + period : 0;
    if (deep >= 0.05) return true;
  }
  return false;
}

std::vector<records::CatchCell> measure_catch_map(const SceneParameters& scene_parameters,
                                                  const CatchMapOptions& o,
                                                  const std::function<void(int, int)>& progress) {
  const std::string scene_name = scene_parameters.kind == SceneKind::kPeg ? "peg" : "socket";
  std::vector<records::CatchCell> cells;
  for (double direction : o.directions)
    for (double offset : o.offsets)
      for (double angle : o.angles)
        for (double speed : o.speeds)
          for (double force : o.forces)
            for (double stiffness : o.stiffnesses)
              for (bool feed_forward : o.feed_forward) {
                records::CatchCell c;
                c.scene = scene_name;
                c.part = o.part;
                c.direction_deg = direction;
                c.offset_mm = offset * 1000;
                c.angle_deg = angle;
                c.speed_mm_s = speed * 1000;
                c.force_n = force;
                c.stiffness_n_m = stiffness;
                c.feed_forward = feed_forward;
                cells.push_back(c);
              }

  const Scene scene = build_scene(scene_parameters);
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex report;
  auto work = [&] {
    SimulationCell cell(scene);
    for (std::size_t i = next++; i < cells.size(); i = next++) {
      records::CatchCell& c = cells[i];
      // Each pass with a longer run-up, so that the arm's stick-slip meets the hole at a
      // different phase.
      for (int d = 0; d < o.passes; ++d) {
        c.caught += catch_pass(cell, o, c.offset_mm * 1e-3, c.speed_mm_s * 1e-3, c.force_n,
                               c.stiffness_n_m, c.feed_forward, c.direction_deg * kDegree,
                               o.run_up * d, c.angle_deg * kDegree);
        ++c.passes;
      }
      const int finished = ++done;
      if (progress) {
        std::lock_guard lock(report);
        progress(finished, static_cast<int>(cells.size()));
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, o.threads); ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return cells;
}

}  // namespace seek::sim
