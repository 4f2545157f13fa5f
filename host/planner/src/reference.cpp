#include "pushgrasp/planner/reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "numeric.hpp"

namespace pushgrasp::planner {

namespace {

using detail::fmt;

// The correction `c` a time `dt` later (its rates held).
PoseCorrection advanced(const PoseCorrection& c, double dt) {
  PoseCorrection a = c;
  a.dx += dt * c.dx_rate;
  a.dy += dt * c.dy_rate;
  a.dtheta += dt * c.dtheta_rate;
  return a;
}

// World velocity of a point fixed at `local` in the frame of the object's commanded pose
// (pose p moving with twist v, corrected by c).
Vec2 pointVelocity(const Pose2& p, const Twist2& v, Vec2 local, const PoseCorrection& c = {}) {
  const Vec2 r = rotate(local, p.theta + c.dtheta);
  return Vec2{v.vx + c.dx_rate, v.vy + c.dy_rate} + (v.omega + c.dtheta_rate) * perp(r);
}
Vec2 pointVelocity(const Trajectory& tr, double t, Vec2 local) { return pointVelocity(tr.pose(t), tr.velocity(t), local); }

// Cubic Hermite curve from p0 (tangent m0) to p1 (tangent m1), σ ∈ [0, 1].
struct Hermite {
  Vec2 p0, m0, p1, m1;
  Vec2 at(double s) const {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  }
  Vec2 d1(double s) const {
    const double s2 = s * s;
    return (6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1;
  }
  Vec2 d2(double s) const {
    return (12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1;
  }
};

double unwrapNear(double angle, double previous) { return previous + wrapAngle(angle - previous); }

// An agent's sample during the push: its centre fixed at `local` in the frame of the object's
// commanded pose. `facing_offset` (object frame) is an omnidirectional agent's heading
// relative to the object.
ReferenceSample pushSample(const PushInstant& m, AgentKind kind, Vec2 local, double facing_offset,
                           const PoseCorrection& c, double theta_prev) {
  ReferenceSample s;
  s.t = m.t;
  const Pose2& po = m.pose;
  const Vec2 p = Vec2{po.x + c.dx, po.y + c.dy} + rotate(local, po.theta + c.dtheta);
  const Vec2 v = pointVelocity(po, m.velocity, local, c);
  s.x = p.x;
  s.y = p.y;
  s.v = norm(v);
  if (kind == AgentKind::DifferentialDrive) {
    s.theta = s.v > 0.0 ? unwrapNear(std::atan2(v.y, v.x), theta_prev) : theta_prev;
    // Heading rate by a central difference of the direction of motion.
    const double ta = m.tp_before, tb = m.tp_after;
    const Vec2 va = pointVelocity(m.pose_before, m.velocity_before, local, advanced(c, ta - m.tp));
    const Vec2 vb = pointVelocity(m.pose_after, m.velocity_after, local, advanced(c, tb - m.tp));
    s.omega = tb > ta ? wrapAngle(std::atan2(vb.y, vb.x) - std::atan2(va.y, va.x)) / (tb - ta) : 0.0;
  } else {
    s.theta = unwrapNear(po.theta + c.dtheta + facing_offset, theta_prev);
    s.omega = m.velocity.omega + c.dtheta_rate;
  }
  return s;
}

}  // namespace

const char* toString(AgentKind k) {
  return k == AgentKind::Omnidirectional ? "omnidirectional" : "differential_drive";
}

References makeReferences(const Trajectory& tr, const Configuration& cfg, const ReferenceOptions& o) {
  if (!(o.dt > 0.0) || !std::isfinite(o.dt)) throw std::invalid_argument("dt: must be finite and > 0 s (got " + fmt(o.dt) + ")");
  if (!(o.approach_duration >= 0.0) || !std::isfinite(o.approach_duration)) {
    throw std::invalid_argument("approach_duration: must be finite and >= 0 s (got " + fmt(o.approach_duration) + ")");
  }
  if (!(o.approach_distance >= 0.0) || !std::isfinite(o.approach_distance)) {
    throw std::invalid_argument("approach_distance: must be finite and >= 0 m (got " + fmt(o.approach_distance) + ")");
  }
  if (!o.start_poses.empty() && o.start_poses.size() != cfg.contacts.size()) {
    throw std::invalid_argument("start_poses: need one per agent (" + std::to_string(cfg.contacts.size()) +
                                "), got " + std::to_string(o.start_poses.size()));
  }
  References refs;
  refs.kind = o.kind;
  refs.dt = o.dt;
  refs.push_start = o.approach_duration;
  refs.push_end = o.approach_duration + tr.duration();
  const auto steps = static_cast<std::size_t>(std::ceil(refs.push_end / o.dt - 1e-9));
  const Pose2 p0 = tr.pose(0.0);

  for (std::size_t i = 0; i < cfg.contacts.size(); ++i) {
    const Contact& c = cfg.contacts[i];
    AgentReference ar;
    const Vec2 local = c.agent_centre;
    const Vec2 contact_pos = transformPoint(p0, local);
    const Vec2 v0 = pointVelocity(tr, 0.0, local);
    const double motion_heading = norm(v0) > 0.0 ? std::atan2(v0.y, v0.x) : p0.theta;
    const double facing_offset = std::atan2(c.normal.y, c.normal.x);  // object frame
    const double contact_heading =
        o.kind == AgentKind::DifferentialDrive ? motion_heading : p0.theta + facing_offset;
    ar.contact = {contact_pos.x, contact_pos.y, contact_heading};
    if (o.start_poses.empty()) {
      const Vec2 back = o.approach_distance * Vec2{std::cos(motion_heading), std::sin(motion_heading)};
      ar.start = {contact_pos.x - back.x, contact_pos.y - back.y, contact_heading};
    } else {
      ar.start = o.start_poses[i];
    }
    const Vec2 ps{ar.start.x, ar.start.y};
    const double dist = norm(contact_pos - ps);
    Hermite path;
    if (o.kind == AgentKind::DifferentialDrive && !o.start_poses.empty()) {
      path = {ps, dist * Vec2{std::cos(ar.start.theta), std::sin(ar.start.theta)}, contact_pos,
              dist * Vec2{std::cos(contact_heading), std::sin(contact_heading)}};
    } else {  // straight segment
      path = {ps, contact_pos - ps, contact_pos, contact_pos - ps};
    }

    double theta_prev = ar.start.theta;
    ar.samples.reserve(steps + 1);
    for (std::size_t k = 0; k <= steps; ++k) {
      const double t = std::min(static_cast<double>(k) * o.dt, refs.push_end);
      ReferenceSample s;
      s.t = t;
      if (t < refs.push_start) {
        const double T = refs.push_start;
        const double tau = t / T;
        const double sig = tau * tau * (3.0 - 2.0 * tau);
        const double sig_dot = 6.0 * tau * (1.0 - tau) / T;
        const Vec2 p = path.at(sig);
        const Vec2 d1 = path.d1(sig);
        s.x = p.x;
        s.y = p.y;
        if (o.kind == AgentKind::DifferentialDrive) {
          const double nd = norm(d1);
          s.theta = nd > 0.0 ? unwrapNear(std::atan2(d1.y, d1.x), theta_prev) : theta_prev;
          s.v = nd * sig_dot;
          s.omega = nd > 0.0 ? cross(d1, path.d2(sig)) / (nd * nd) * sig_dot : 0.0;
        } else {
          // Omnidirectional: turn from the start heading to the contact heading on the same law.
          const double dth = wrapAngle(ar.contact.theta - ar.start.theta);
          s.theta = ar.start.theta + sig * dth;
          s.v = norm(d1) * sig_dot;
          s.omega = dth * sig_dot;
        }
      } else {
        s = pushSample(pushInstant(tr, refs, t), o.kind, local, facing_offset, {}, theta_prev);
      }
      theta_prev = s.theta;
      ar.samples.push_back(s);
    }
    refs.agents.push_back(std::move(ar));
  }
  return refs;
}

Pose2 objectPoseAt(const Trajectory& trajectory, const References& references, double t) {
  return trajectory.pose(std::max(0.0, t - references.push_start));
}

Vec2 agentOffset(const Trajectory& trajectory, const AgentReference& agent) {
  const Pose2 p0 = trajectory.pose(0.0);
  return rotate(Vec2{agent.contact.x - p0.x, agent.contact.y - p0.y}, -p0.theta);
}

PushInstant pushInstant(const Trajectory& trajectory, const References& references, double t) {
  PushInstant m;
  m.t = t;
  m.tp = t - references.push_start;
  m.pose = trajectory.pose(m.tp);
  m.velocity = trajectory.velocity(m.tp);
  const double fd = std::min(1e-4, 0.25 * trajectory.duration());
  m.tp_before = std::max(m.tp - fd, 0.0);
  m.tp_after = std::min(m.tp + fd, trajectory.duration());
  m.pose_before = trajectory.pose(m.tp_before);
  m.velocity_before = trajectory.velocity(m.tp_before);
  m.pose_after = trajectory.pose(m.tp_after);
  m.velocity_after = trajectory.velocity(m.tp_after);
  m.initial_theta = trajectory.pose(0.0).theta;
  return m;
}

ReferenceSample correctedPushSample(const PushInstant& instant, const References& references,
                                    const AgentReference& agent, Vec2 offset, const PoseCorrection& correction,
                                    double theta_near) {
  const double facing_offset = wrapAngle(agent.contact.theta - instant.initial_theta);
  return pushSample(instant, references.kind, offset, facing_offset, correction, theta_near);
}

ReferenceSample correctedPushSample(const Trajectory& trajectory, const References& references,
                                    const AgentReference& agent, Vec2 offset, double t,
                                    const PoseCorrection& correction, double theta_near) {
  PushInstant m = pushInstant(trajectory, references, std::clamp(t, references.push_start, references.push_end));
  return correctedPushSample(m, references, agent, offset, correction, theta_near);
}

}  // namespace pushgrasp::planner
