#include "services/sim/catch_map.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <numbers>
#include <thread>

#include "services/sim/cell.h"

namespace seek::sim {

bool catch_pass(SimulationCell& cell, const CatchMapOptions& o, double offset, double speed,
                double force, double stiffness, bool feed_forward, double direction,
                double run_up) {
  const Scene& scene = cell.scene();
  const Eigen::Vector2d along(std::cos(direction), std::sin(direction));
  const Eigen::Vector2d across(-along.y(), along.x());
  const Eigen::Vector2d start =
      scene.hole.head<2>() - along * (o.chord / 2 + run_up) + across * offset;
  const double period = 0.001;
  cell.reset(ToolVector(start.x(), start.y(), 0, scene.hole[2]));

  // Stiffness along and across the chord, on the controller's diagonal axes (as the agent
  // projects it: search_controller.h).
  ImpedanceTarget target;
  const double extra = o.stiffness_along - stiffness;
  target.stiffness = {stiffness + extra * along.x() * along.x(),
                      stiffness + extra * along.y() * along.y(), o.stiffness_z, 20};
  target.damping_ratio = {0.7, 0.7, 0.7, 0.7};
  target.setpoint = ToolVector(start.x(), start.y(), -force / o.stiffness_z, scene.hole[2]);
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

std::vector<CatchCell> measure_catch_map(const SceneParameters& scene_parameters,
                                         const CatchMapOptions& o,
                                         const std::function<void(int, int)>& progress) {
  std::vector<CatchCell> cells;
  for (double force : o.forces)
    for (bool feed_forward : o.feed_forward)
      for (double stiffness : o.stiffnesses)
        for (double speed : o.speeds)
          for (double offset : o.offsets)
            cells.push_back({offset, speed, force, stiffness, feed_forward, 0, 0});

  const Scene scene = build_scene(scene_parameters);
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex report;
  auto work = [&] {
    SimulationCell cell(scene);
    for (std::size_t i = next++; i < cells.size(); i = next++) {
      CatchCell& c = cells[i];
      // Along the controller's axes, where its diagonal stiffness is the stiffness along and
      // across the chord; each pass with a longer run-up, so that the arm's stick-slip meets
      // the hole at a different phase.
      for (int d = 0; d < o.passes; ++d) {
        const double direction = std::numbers::pi / 2 * (d % 4);
        const double run_up = 0.00037 * d;
        c.caught += catch_pass(cell, o, c.offset, c.speed, c.force, c.stiffness, c.feed_forward,
                               direction, run_up);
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

std::string catch_map_csv(const std::vector<CatchCell>& cells) {
  std::string out =
      "offset_mm,speed_mm_s,force_n,stiffness_n_m,feed_forward,passes,caught,p_caught\n";
  char line[160];
  for (const CatchCell& c : cells) {
    std::snprintf(line, sizeof line, "%.3f,%.1f,%.1f,%.0f,%d,%d,%d,%.4f\n", c.offset * 1000,
                  c.speed * 1000, c.force, c.stiffness, c.feed_forward ? 1 : 0, c.passes, c.caught,
                  c.probability());
    out += line;
  }
  return out;
}

}  // namespace seek::sim
