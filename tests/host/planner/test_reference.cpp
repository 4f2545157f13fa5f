// Per-agent references.
#include <catch2/catch.hpp>

#include <cmath>

#include "pushgrasp/planner/planner.hpp"

using namespace pushgrasp::planner;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
Configuration someConfiguration(const GraspProblem& p) {
  GeneratorOptions go;
  auto c = drawConfiguration(p, go, 2, 0);
  REQUIRE(c);
  return *c;
}
}  // namespace

TEST_CASE("omnidirectional references carry the agents rigidly with the object") {
  WaypointsSpec w;  // a trajectory that also turns, to exercise θ
  w.waypoints = {{0.0, {0.0, 0.0, 0.0}}, {10.0, {0.3, 0.1, 0.4}}, {20.0, {0.6, 0.0, 0.2}}};
  const Trajectory tr(w);
  const GraspProblem p = GraspProblem::make(*objectPreset("ellipse"), tr);
  const Configuration cfg = someConfiguration(p);
  ReferenceOptions ro;
  ro.dt = 0.05;
  const References refs = makeReferences(tr, cfg, ro);
  CHECK(refs.push_start == 4.0);
  CHECK_THAT(refs.push_end, WithinAbs(24.0, 1e-12));
  REQUIRE(refs.agents.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    const AgentReference& a = refs.agents[i];
    CHECK_THAT(a.samples.back().t, WithinAbs(24.0, 1e-12));
    CHECK_THAT(a.samples.front().x, WithinAbs(a.start.x, 1e-15));
    for (const ReferenceSample& s : a.samples) {
      const Pose2 po = objectPoseAt(tr, refs, s.t);
      const Vec2 expected = transformPoint(po, cfg.contacts[i].agent_centre);
      if (s.t >= refs.push_start) {
        CHECK_THAT(s.x, WithinAbs(expected.x, 1e-12));
        CHECK_THAT(s.y, WithinAbs(expected.y, 1e-12));
      }
    }
    // At push_start the agent is at its contact pose, at rest from the approach.
    const ReferenceSample& at_contact = a.samples[static_cast<std::size_t>(std::lround(refs.push_start / ro.dt))];
    CHECK_THAT(at_contact.x, WithinAbs(a.contact.x, 1e-12));
    CHECK_THAT(at_contact.y, WithinAbs(a.contact.y, 1e-12));
    // Default start: approach_distance back along the initial direction of motion.
    CHECK_THAT(std::hypot(a.contact.x - a.start.x, a.contact.y - a.start.y), WithinRel(0.1, 1e-12));
  }
}

TEST_CASE("differential-drive references: heading is the direction of motion, v and omega consistent") {
  const Trajectory tr = *trajectoryPreset("sine2");
  const GraspProblem p = GraspProblem::make(*objectPreset("ellipse"), tr);
  const Configuration cfg = someConfiguration(p);
  ReferenceOptions ro;
  ro.kind = AgentKind::DifferentialDrive;
  ro.dt = 0.01;
  ro.start_poses = {{-0.4, 0.3, 0.0}, {-0.4, 0.0, 0.5}, {-0.4, -0.3, -0.5}};
  const References refs = makeReferences(tr, cfg, ro);
  for (const AgentReference& a : refs.agents) {
    for (std::size_t k = 1; k + 1 < a.samples.size(); ++k) {
      const ReferenceSample& s0 = a.samples[k - 1];
      const ReferenceSample& s = a.samples[k];
      const ReferenceSample& s1 = a.samples[k + 1];
      if (std::abs(s.t - refs.push_start) < 0.03) continue;  // the speed jumps at the contact
      const double h = s1.t - s0.t;
      const double vx = (s1.x - s0.x) / h, vy = (s1.y - s0.y) / h;
      // no lateral motion: velocity along the heading, forward speed v
      CHECK_THAT(vx * std::cos(s.theta) + vy * std::sin(s.theta), WithinAbs(s.v, 1e-4));
      CHECK_THAT(-vx * std::sin(s.theta) + vy * std::cos(s.theta), WithinAbs(0.0, 1e-4));
      CHECK_THAT((s1.theta - s0.theta) / h, WithinAbs(s.omega, 2e-3));
    }
    CHECK(a.samples.front().x == a.start.x);
    CHECK(a.samples.front().v == 0.0);
  }
  ReferenceOptions bad = ro;
  bad.start_poses.pop_back();
  CHECK_THROWS_WITH(makeReferences(tr, cfg, bad), Catch::Contains("start_poses"));
}

TEST_CASE("corrected push samples: zero correction is the plan's reference, a correction moves the agents rigidly") {
  const Trajectory tr = *trajectoryPreset("sine2");
  const GraspProblem p = GraspProblem::make(*objectPreset("ellipse"), tr);
  const Configuration cfg = someConfiguration(p);
  for (const AgentKind kind : {AgentKind::DifferentialDrive, AgentKind::Omnidirectional}) {
    ReferenceOptions ro;
    ro.kind = kind;
    ro.dt = 0.02;
    const References refs = makeReferences(tr, cfg, ro);
    for (std::size_t i = 0; i < refs.agents.size(); ++i) {
      const AgentReference& a = refs.agents[i];
      const Vec2 offset = agentOffset(tr, a);
      CHECK_THAT(offset.x, WithinAbs(cfg.contacts[i].agent_centre.x, 1e-12));
      CHECK_THAT(offset.y, WithinAbs(cfg.contacts[i].agent_centre.y, 1e-12));
      for (std::size_t k = 1; k < a.samples.size(); ++k) {
        const ReferenceSample& s = a.samples[k];
        if (s.t < refs.push_start) continue;
        const ReferenceSample c = correctedPushSample(tr, refs, a, offset, s.t, {}, a.samples[k - 1].theta);
        CHECK(c.x == s.x);
        CHECK(c.y == s.y);
        CHECK(c.theta == s.theta);
        CHECK(c.v == s.v);
        CHECK(c.omega == s.omega);
      }
    }
  }
  // A constant correction: every agent's centre is the rigid transform of the object's pose
  // corrected by (dx, dy, dθ); with rates, velocities are the corrected positions' derivative.
  ReferenceOptions ro;
  ro.kind = AgentKind::DifferentialDrive;
  ro.dt = 0.02;
  const References refs = makeReferences(tr, cfg, ro);
  const PoseCorrection fixed{0.01, -0.02, 0.1, 0.0, 0.0, 0.0};
  const PoseCorrection moving{0.01, -0.02, 0.1, 0.004, 0.003, -0.02};
  for (const AgentReference& a : refs.agents) {
    const Vec2 offset = agentOffset(tr, a);
    for (const double t : {refs.push_start + 1.0, refs.push_start + 3.7, refs.push_end - 1.0}) {
      const Pose2 po = tr.pose(t - refs.push_start);
      const Vec2 expected = transformPoint({po.x + 0.01, po.y - 0.02, po.theta + 0.1}, offset);
      const ReferenceSample s = correctedPushSample(tr, refs, a, offset, t, fixed, 0.0);
      CHECK_THAT(s.x, WithinAbs(expected.x, 1e-12));
      CHECK_THAT(s.y, WithinAbs(expected.y, 1e-12));
      // velocity of the moving correction against a central difference of its positions
      const double h = 1e-5;
      const auto at = [&](double dt) {
        PoseCorrection c = moving;
        c.dx += dt * c.dx_rate;
        c.dy += dt * c.dy_rate;
        c.dtheta += dt * c.dtheta_rate;
        return correctedPushSample(tr, refs, a, offset, t + dt, c, 0.0);
      };
      const ReferenceSample m = at(0.0), m0 = at(-h), m1 = at(h);
      const double vx = (m1.x - m0.x) / (2 * h), vy = (m1.y - m0.y) / (2 * h);
      CHECK_THAT(std::hypot(vx, vy), WithinAbs(m.v, 1e-7));
      CHECK_THAT(wrapAngle(std::atan2(vy, vx) - m.theta), WithinAbs(0.0, 1e-6));
      CHECK_THAT(wrapAngle(m1.theta - m0.theta) / (2 * h), WithinAbs(m.omega, 1e-3));
    }
  }
}
