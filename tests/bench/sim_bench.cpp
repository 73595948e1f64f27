// seek-sim's physics speed in contact: the tool pressed onto the fixture and dragged across the
// hole (peg) or the socket's pins (socket) under the impedance law, as a search drives it. The
// counter real_time_factor is simulated seconds per wall second of the physics alone (the FRI
// exchange of a lockstep campaign comes on top; see README "Performance").

#include <benchmark/benchmark.h>

#include "services/sim/cell.h"

namespace seek::sim {
namespace {

void drag_across(benchmark::State& state, SceneKind kind) {
  SceneParameters parameters;
  parameters.kind = kind;
  SimulationCell cell(build_scene(parameters));
  const double period = 0.001, speed = 0.01;  // s, m/s
  double simulated = 0;
  for (auto _ : state) {
    // A chord 0.5 mm off the target's axis, from 15 mm before it to 15 mm past it.
    const ToolVector start(-0.015, 0.0005, 0.0005, 0.0);
    cell.reset(start);
    ImpedanceTarget target;
    target.stiffness = {1500, 300, 500, 20};
    target.damping_ratio = {0.7, 0.7, 0.7, 0.7};
    for (double t = 0; t < 3.0; t += period) {
      target.setpoint = start + ToolVector(speed * t, 0, -0.02, 0);
      cell.step(target, period);
    }
    simulated += 3.0;
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_PegDragAcrossTheHole(benchmark::State& state) { drag_across(state, SceneKind::kPeg); }
void BM_SocketDragAcrossThePins(benchmark::State& state) { drag_across(state, SceneKind::kSocket); }
BENCHMARK(BM_PegDragAcrossTheHole)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SocketDragAcrossThePins)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace seek::sim

BENCHMARK_MAIN();
