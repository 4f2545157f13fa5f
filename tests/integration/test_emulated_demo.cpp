// The whole chain on emulated robots: plan → differential-drive references → host Fleet →
// emulated CAN bus (the protocol's frames) → one firmware core per robot (LTV-MPC) → Box2D.
#include <catch2/catch.hpp>

#include <string>

#include "pushgrasp/planner/planner.hpp"
#include "pushgrasp/sim/emulated_mission.hpp"
#include "diff_drive_plan.hpp"

namespace {

using namespace pushgrasp;

using testing::diffDrivePlan;

}  // namespace

TEST_CASE("the case study (smooth bumpers) succeeds on emulated e-pucks within the deviation bound") {
  const planner::Plan plan = diffDrivePlan("tests/integration/ellipse_smooth_bumpers.json");
  const sim::EmulatedMissionResult r = sim::runEmulatedMission(plan);
  INFO(r.mission.failure << "\n" << r.mission.report);
  CHECK(r.mission.completed);
  CHECK_FALSE(r.mission.emergency_stopped);
  CHECK(r.success);
  // Deviation bound: 1 cm of the object from its reference path over the 1 m push.
  CHECK(r.max_deviation < 0.01);
  CHECK(r.delta < 0.2);
  // E is at least the floor friction's work per unit length (μ m g ≈ 1.96 N).
  CHECK(r.E > 0.95 * 0.4 * 0.5 * 9.81);
  REQUIRE(r.robots.size() == 3);
  for (const auto& robot : r.robots) {
    CHECK(robot.kept_contact);
    CHECK(robot.max_tracking_error < 0.01);
    CHECK(robot.telemetry.reports > 50);
    CHECK(robot.telemetry.last_stop_reason == "end_of_reference");
  }
  // The bus carried the protocol's frames; nothing was lost on a clean bus.
  CHECK(r.bus.sent > 1000);
  CHECK(r.bus.lost == 0);
  // The trace ends with every core idle and its wheels at rest.
  REQUIRE_FALSE(r.trace.empty());
  for (const auto& robot : r.trace.back().robots) {
    CHECK(robot.state == 0);
    CHECK(robot.left_steps_per_s == 0);
    CHECK(robot.right_steps_per_s == 0);
  }
}

TEST_CASE("10 % frame loss and a robot that stops answering: the whole team stops safely with a report") {
  const planner::Plan plan = diffDrivePlan("tests/integration/ellipse_smooth_bumpers.json");
  sim::EmulatedMissionOptions o;
  o.emulator.faults.loss = 0.10;
  o.emulator.bus_seed = 7;
  o.silent_robot = 1;  // node 2
  o.silence_at = 6.0;
  const sim::EmulatedMissionResult r = sim::runEmulatedMission(plan, o);
  INFO(r.mission.failure << "\n" << r.mission.report);
  CHECK_FALSE(r.mission.completed);
  CHECK_FALSE(r.success);
  CHECK(r.mission.emergency_stopped);
  CHECK(r.bus.lost > 0);
  // The report names the robot and why.
  CHECK(r.mission.failure.find("node 2") != std::string::npos);
  CHECK(r.mission.failure.find("silent") != std::string::npos);
  CHECK(r.mission.report.find("failed") != std::string::npos);
  // The robots that still answer acknowledged the e-stop.
  CHECK(r.robots[0].telemetry.last_stop_reason == "emergency_stop");
  CHECK(r.robots[2].telemetry.last_stop_reason == "emergency_stop");
  // Every core — the silent one too, which still hears the bus — ends in fault with its
  // wheels at zero, and the bodies are at rest.
  REQUIRE_FALSE(r.trace.empty());
  const auto& last = r.trace.back();
  for (std::size_t i = 0; i < last.robots.size(); ++i) {
    INFO("robot index " << i);
    CHECK(last.robots[i].state == 4);
    CHECK(last.robots[i].left_steps_per_s == 0);
    CHECK(last.robots[i].right_steps_per_s == 0);
  }
  // The run stopped well before the end of the reference.
  CHECK(r.simulated_time < plan.references.push_end);
}

TEST_CASE("missionFromPlan converts references to the wire format and rejects bad node lists") {
  const planner::Plan plan = diffDrivePlan("tests/integration/ellipse_smooth_bumpers.json");
  const sim::Mission m = sim::missionFromPlan(plan);
  REQUIRE(m.robots.size() == 3);
  CHECK(m.robots[1].node == 2);
  CHECK(m.robots[0].parameters.reference_period_us == 20000);
  const auto& s = plan.references.agents[0].samples[10];
  const auto& p = m.robots[0].reference[10];
  // Independent values: Q16 metres, Q15 m/s, Q12 rad/s.
  CHECK(static_cast<double>(p.x_m_q16) / 65536.0 == Approx(s.x).margin(1.0 / 65536.0));
  CHECK(static_cast<double>(p.y_m_q16) / 65536.0 == Approx(s.y).margin(1.0 / 65536.0));
  CHECK(static_cast<double>(p.v_m_per_s_q15) / 32768.0 == Approx(s.v).margin(1.0 / 32768.0));
  CHECK(static_cast<double>(p.omega_rad_per_s_q12) / 4096.0 == Approx(s.omega).margin(1.0 / 4096.0));
  const std::uint8_t two[] = {1, 2};
  CHECK_THROWS_WITH(sim::missionFromPlan(plan, two), Catch::Contains("nodes"));
  const std::uint8_t dup[] = {1, 2, 2};
  CHECK_THROWS_WITH(sim::missionFromPlan(plan, dup), Catch::Contains("used twice"));
  planner::ReferenceSample fast = s;
  fast.v = 1.5;
  CHECK_THROWS_WITH(sim::toWirePoint(fast, "here"), Catch::Contains("here.v"));
}
