// Object feedback: the correction law and its streaming (unit), and the push with and without it
// on emulated e-pucks (the case study, and the planner's default scenario, which fails open loop).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "pushgrasp/link/memory_bus.hpp"
#include "pushgrasp/planner/planner.hpp"
#include "pushgrasp/sim/emulated_mission.hpp"
#include "pushgrasp/sim/object_feedback.hpp"
#include "diff_drive_plan.hpp"

namespace {

using namespace pushgrasp;

using testing::diffDrivePlan;

double q16(std::int32_t raw) { return static_cast<double>(raw) / 65536.0; }

// A fleet of the mission's robots on a bus nobody answers: nothing is ever sent, so every
// point can be rewritten.
struct IdleFleet {
  link::MemoryBus bus;
  std::unique_ptr<link::Transport> port = bus.connect("host");
  std::uint64_t now_us = 0;
  link::Fleet fleet;
  IdleFleet(const sim::Mission& mission, std::uint16_t ahead)
      : fleet(*port, config(ahead), [this] { return now_us; }) {
    for (const auto& r : mission.robots) fleet.addRobot(r.node, r.parameters, r.reference);
  }
  static link::FleetConfig config(std::uint16_t ahead) {
    link::FleetConfig c;
    c.max_ahead_points = ahead;
    c.session_seed = 1;
    return c;
  }
};

}  // namespace

TEST_CASE("object feedback: a constant error is integrated, rate limited, saturated and streamed as a rigid formation") {
  const planner::Plan plan = diffDrivePlan("tests/integration/ellipse_smooth_bumpers.json");
  const sim::Mission mission = sim::missionFromPlan(plan);
  const planner::References& refs = plan.references;
  const std::uint16_t ahead = sim::requiredAheadPoints(mission);
  CHECK(ahead == 20 + 16);  // horizon 20 × 20 ms / 20 ms + slack
  IdleFleet f(mission, ahead);
  sim::ObjectFeedbackOptions o;  // K_p 0, K_i 0.5 /s, |Δ| ≤ 10 mm, 20 mm/s
  o.max_accel = 0.2;             // short ramps: the schedule reaches its target inside the window
  o.max_angle_accel = 2.0;
  sim::ObjectFeedback fb(plan, mission, o);
  std::vector<std::string> events;
  fb.on_event = [&](double, const std::string& what) { events.push_back(what); };

  // Before the push, poses are ignored and nothing changes.
  fb.observe(refs.push_start - 1.0, {0.0, 0.0, 0.0});
  fb.apply(f.fleet, refs.push_start - 1.0);
  CHECK(fb.summary().outside_push == 1);
  for (std::size_t i = 0; i < mission.robots.size(); ++i)
    CHECK(f.fleet.robot(mission.robots[i].node).reference == mission.robots[i].reference);

  // The object 4 mm behind and 2 mm beside its reference, turned by +0.02 rad, for 2 s.
  const double ex = 0.004, ey = -0.002, eth = -0.02;
  const double t0 = refs.push_start + 0.5;
  for (int k = 0; k <= 100; ++k) {
    const double t = t0 + 0.02 * k;
    const planner::Pose2 r = planner::objectPoseAt(plan.scenario.trajectory, refs, t);
    fb.observe(t, {r.x - ex, r.y - ey, r.theta - eth});
  }
  fb.apply(f.fleet, t0 + 2.0);
  CHECK(fb.summary().used == 101);
  CHECK(events.empty());
  // Δ = K_i ∫e dt = 0.5 × 2 s × e, reached from 0 with bounded rate and acceleration.
  const std::size_t first = static_cast<std::size_t>(std::ceil(refs.push_start / refs.dt - 1e-9));
  const std::size_t far = first + ahead + 28;
  const planner::PoseCorrection c = fb.correctionAt(far);
  CHECK(c.dx == Approx(0.5 * 2.0 * ex).margin(1e-12));
  CHECK(c.dy == Approx(0.5 * 2.0 * ey).margin(1e-12));
  CHECK(c.dtheta == Approx(0.5 * 2.0 * eth).margin(1e-12));
  const double dt = refs.dt;
  for (std::size_t k = first + 1; k < far; ++k) {
    const planner::PoseCorrection z = fb.correctionAt(k - 2), a = fb.correctionAt(k - 1), b = fb.correctionAt(k);
    CHECK(std::abs(b.dx - a.dx) <= o.max_rate * dt + 1e-12);
    CHECK(std::abs(b.dy - a.dy) <= o.max_rate * dt + 1e-12);
    CHECK(std::abs(b.dtheta - a.dtheta) <= o.max_angle_rate * dt + 1e-12);
    // the rate changes by at most the acceleration bound (up to three times it on the last,
    // braking step onto the target)
    CHECK(std::abs((b.dx - a.dx) - (a.dx - z.dx)) <= 3.0 * o.max_accel * dt * dt + 1e-12);
    CHECK(std::abs((b.dtheta - a.dtheta) - (a.dtheta - z.dtheta)) <= 3.0 * o.max_angle_accel * dt * dt + 1e-12);
  }
  CHECK(fb.correctionAt(first).dx == Approx(0.0).margin(o.max_rate * refs.dt + 1e-12));

  // Every robot's streamed point is its planned offset around the corrected object pose, with
  // the heading, speed and turn rate of that corrected path.
  for (std::size_t i = 0; i < mission.robots.size(); ++i) {
    const auto& points = f.fleet.robot(mission.robots[i].node).reference;
    const planner::Vec2 offset = planner::agentOffset(plan.scenario.trajectory, refs.agents[i]);
    for (std::size_t k = first; k < far; ++k) {
      const planner::ReferenceSample want = planner::correctedPushSample(
          plan.scenario.trajectory, refs, refs.agents[i], offset, refs.agents[i].samples[k].t, fb.correctionAt(k),
          refs.agents[i].samples[k].theta);
      CHECK(points[k] == sim::toWirePoint(want, "test"));
      if (k > first) {
        // The heading turns from the plan's only as far as the correction's rate can change in
        // one period: atan((√2 max_accel + max_angle_accel |offset|) dt / v) (+ wire rounding).
        const auto& n0 = refs.agents[i].samples[k - 1];
        const auto& n1 = refs.agents[i].samples[k];
        const double step = std::remainder(
            static_cast<double>(points[k].theta_rad_q13 - points[k - 1].theta_rad_q13) / 8192.0 - (n1.theta - n0.theta),
            2.0 * 3.141592653589793);
        const double bound =
            std::atan((std::sqrt(2.0) * o.max_accel + o.max_angle_accel * std::hypot(offset.x, offset.y)) * dt /
                      std::min(n0.v, n1.v)) + 2.0 / 8192.0;
        CHECK(std::abs(step) <= bound);
      }
    }
    for (const std::size_t k : {first + 10, far - 5}) {
      const planner::PoseCorrection ck = fb.correctionAt(k);
      const planner::Pose2 r = planner::objectPoseAt(plan.scenario.trajectory, refs, refs.agents[i].samples[k].t);
      const planner::Vec2 want = planner::transformPoint({r.x + ck.dx, r.y + ck.dy, r.theta + ck.dtheta}, offset);
      CHECK(q16(points[k].x_m_q16) == Approx(want.x).margin(1.0 / 65536.0));
      CHECK(q16(points[k].y_m_q16) == Approx(want.y).margin(1.0 / 65536.0));
    }
    // The approach is never touched.
    for (std::size_t k = 0; k < first; ++k) CHECK(points[k] == mission.robots[i].reference[k]);
  }
  CHECK(fb.summary().points_rewritten > 0);

  // Saturation: a 5 cm error for 2 s more is clamped to |Δ| ≤ 10 mm; a pose beyond the gate is
  // rejected with one event.
  for (int k = 1; k <= 100; ++k) {
    const double t = t0 + 2.0 + 0.02 * k;
    const planner::Pose2 r = planner::objectPoseAt(plan.scenario.trajectory, refs, t);
    fb.observe(t, {r.x - 0.05, r.y, r.theta});
  }
  const double t1 = t0 + 4.0;
  const planner::Pose2 r1 = planner::objectPoseAt(plan.scenario.trajectory, refs, t1 + 0.02);
  fb.observe(t1 + 0.02, {r1.x + 0.5, r1.y, r1.theta});
  fb.observe(t1 + 0.04, {r1.x + 0.5, r1.y, r1.theta});
  CHECK(fb.summary().rejected == 2);
  REQUIRE(events.size() == 1);
  CHECK(events[0].find("rejected") != std::string::npos);
  fb.apply(f.fleet, t1);
  const planner::PoseCorrection s = fb.correctionAt(first + 400);
  CHECK(std::hypot(s.dx, s.dy) == Approx(o.max_offset).margin(1e-9));

  // No pose for longer than the timeout: one "lost" event, the correction is held.
  fb.apply(f.fleet, t1 + 0.2);
  CHECK(fb.summary().losses == 0);
  fb.apply(f.fleet, t1 + 1.0);
  CHECK(fb.summary().losses == 1);
  REQUIRE(events.size() == 2);
  CHECK(events[1].find("lost") != std::string::npos);
  CHECK(std::hypot(fb.correctionAt(first + 400).dx, fb.correctionAt(first + 400).dy) == Approx(o.max_offset));

  // A fresh pose resumes the feedback; one already older than the timeout when it arrives is
  // stale: rejected.
  const planner::Pose2 r2 = planner::objectPoseAt(plan.scenario.trajectory, refs, t1 + 1.1);
  fb.observe(t1 + 1.1, {r2.x, r2.y, r2.theta}, 0.01);
  REQUIRE(events.size() == 3);
  CHECK(events[2].find("resumed") != std::string::npos);
  fb.observe(t1 + 1.2, {r2.x, r2.y, r2.theta}, 0.6);
  CHECK(fb.summary().rejected == 3);
  REQUIRE(events.size() == 4);
  CHECK(events[3].find("stale") != std::string::npos);
}

TEST_CASE("object feedback: bad options, a mismatched mission and an unbounded stream are refused") {
  const planner::Plan plan = diffDrivePlan("tests/integration/ellipse_smooth_bumpers.json");
  const sim::Mission mission = sim::missionFromPlan(plan);
  sim::ObjectFeedbackOptions bad;
  bad.max_offset = -1.0;
  CHECK_THROWS_WITH(sim::ObjectFeedback(plan, mission, bad), Catch::Contains("max_offset") && Catch::Contains("[0, 0.5]"));
  sim::ObjectFeedbackOptions fast;
  fast.max_rate = 0.5;
  fast.max_angle_rate = 5.0;  // 0.05 + 0.71 + 5 × 0.2 m/s: beyond the wire's 1 m/s
  CHECK_THROWS_WITH(sim::ObjectFeedback(plan, mission, fast), Catch::Contains("1 m/s"));
  sim::Mission fewer = mission;
  fewer.robots.pop_back();
  CHECK_THROWS_WITH(sim::ObjectFeedback(plan, fewer), Catch::Contains("2 robots, the plan 3"));
  IdleFleet f(mission, 0);
  sim::ObjectFeedback fb(plan, mission);
  CHECK_THROWS_WITH(fb.apply(f.fleet, 1.0), Catch::Contains("max_ahead_points"));
}

TEST_CASE("object feedback on emulated e-pucks: the case study deviates less, the default scenario is rescued") {
  sim::EmulatedMissionOptions open;
  open.record_trace = false;
  sim::EmulatedMissionOptions closed = open;
  closed.object_feedback = sim::ObjectFeedbackOptions{};

  SECTION("case study (smooth bumpers)") {
    const planner::Plan plan = diffDrivePlan("tests/integration/ellipse_smooth_bumpers.json");
    const sim::EmulatedMissionResult a = sim::runEmulatedMission(plan, open);
    const sim::EmulatedMissionResult b = sim::runEmulatedMission(plan, closed);
    INFO("open max " << a.max_deviation << " mean " << a.mean_deviation << " | feedback max " << b.max_deviation
                     << " mean " << b.mean_deviation);
    CHECK(a.success);
    CHECK(b.success);
    REQUIRE(b.feedback);
    CHECK(b.feedback->used > 900);
    CHECK(b.feedback->rejected == 0);
    CHECK(b.mean_deviation < 0.5 * a.mean_deviation);
    CHECK(b.max_deviation < a.max_deviation);
    CHECK(b.final_angle_error < a.final_angle_error);
  }
  SECTION("default scenario (contact friction 0.5): one robot beyond its stall force turns the object open loop") {
    const planner::Plan plan = diffDrivePlan("host/scenarios/default.json");
    const sim::EmulatedMissionResult a = sim::runEmulatedMission(plan, open);
    const sim::EmulatedMissionResult b = sim::runEmulatedMission(plan, closed);
    INFO("open max " << a.max_deviation << " angle " << a.final_angle_error << " | feedback max " << b.max_deviation
                     << " angle " << b.final_angle_error);
    CHECK_FALSE(a.success);
    CHECK(a.final_angle_error > 0.3);
    CHECK(b.success);
    CHECK(b.max_deviation < 0.005);
    CHECK(b.final_angle_error < 0.05);
  }
  SECTION("the pose sensor fails mid-push: feedback is lost, the correction held, the run completes") {
    const planner::Plan plan = diffDrivePlan("tests/integration/ellipse_smooth_bumpers.json");
    closed.pose_sensor.fails_at = 12.0;
    const sim::EmulatedMissionResult b = sim::runEmulatedMission(plan, closed);
    CHECK(b.mission.completed);
    CHECK(b.success);
    REQUIRE(b.feedback);
    CHECK(b.feedback->losses == 1);
    bool lost_event = false;
    for (const auto& e : b.mission.events) lost_event = lost_event || e.find("object feedback lost") != std::string::npos;
    CHECK(lost_event);
  }
}
