// Emulator speed: the case study (ellipse, three e-pucks, 1 m curved push, 4 s approach) run
// end to end — host Fleet streaming over the emulated CAN bus, three firmware cores (LTV-MPC,
// N = 20, 20 iterations, 50 Hz), Box2D at 200 Hz. Counter real_time_factor = simulated
// seconds per CPU second of the one thread (target ≥ 200×); the wall time is the Time column.
// object_feedback:1 adds the emulated motion capture and the host's reference corrections.
#include <benchmark/benchmark.h>

#include <string>

#include "pushgrasp/planner/planner.hpp"
#include "pushgrasp/sim/emulated_mission.hpp"
#include "scenario_json.hpp"

namespace {

using namespace pushgrasp;

const planner::Plan& casePlan() {
  static const planner::Plan plan = [] {
    planner::Scenario sc =
        cli::readScenario(std::string(PUSHGRASP_SOURCE_DIR) + "/tests/integration/ellipse_smooth_bumpers.json");
    sc.agents.kind = planner::AgentKind::DifferentialDrive;
    planner::SelectionOptions so;
    so.samples = 200;
    return planner::planScenario(sc, so);
  }();
  return plan;
}

// Argument 1: with object feedback (emulated motion capture at 50 Hz, references corrected
// while streaming).
void BM_EmulatedCaseStudy(benchmark::State& state) {
  const planner::Plan& plan = casePlan();
  sim::EmulatedMissionOptions o;
  o.record_trace = false;
  o.emulator.bus_name.clear();
  if (state.range(0) != 0) o.object_feedback = sim::ObjectFeedbackOptions{};
  double simulated = 0.0;
  bool success = true;
  for (auto _ : state) {
    const sim::EmulatedMissionResult r = sim::runEmulatedMission(plan, o);
    simulated += r.simulated_time;
    success = success && r.success;
    benchmark::DoNotOptimize(r.E);
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["simulated_s"] = simulated / static_cast<double>(state.iterations());
  state.counters["success"] = success ? 1.0 : 0.0;
}
BENCHMARK(BM_EmulatedCaseStudy)->ArgName("object_feedback")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
