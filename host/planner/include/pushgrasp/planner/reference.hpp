// Per-agent reference trajectories: each agent keeps its pose relative to the object while
// the object follows its trajectory, after an approach from a start pose to the contact.
//
// TIME. References start at t = 0 with the approach; the push starts at
// References::push_start (= approach_duration) and ends at push_start + trajectory duration.
// During the push the object is at trajectory.pose(t − push_start).
#pragma once

#include <cstddef>
#include <vector>

#include "pushgrasp/planner/geometry.hpp"
#include "pushgrasp/planner/grasp.hpp"
#include "pushgrasp/planner/trajectory.hpp"

namespace pushgrasp::planner {

enum class AgentKind {
  Omnidirectional,   ///< follows (x, y)(t); θ is the heading towards the object (informative)
  DifferentialDrive  ///< θ is the direction of motion, v ≥ 0 along it, ω = θ̇
};
const char* toString(AgentKind k);

/// One sample of an agent's reference, world frame.
struct ReferenceSample {
  double t = 0.0;      ///< [s]
  double x = 0.0;      ///< [m]
  double y = 0.0;      ///< [m]
  double theta = 0.0;  ///< [rad], continuous (not wrapped)
  double v = 0.0;      ///< forward speed [m/s] (differential drive) or speed ‖ṗ‖ (omni)
  double omega = 0.0;  ///< θ̇ [rad/s]
};

struct AgentReference {
  Pose2 start;    ///< pose at t = 0 (world)
  Pose2 contact;  ///< pose at t = push_start, touching the object at its initial pose
  std::vector<ReferenceSample> samples;  ///< every dt from 0 to the end, both included
};

struct References {
  AgentKind kind = AgentKind::Omnidirectional;
  double dt = 0.02;          ///< [s]
  double push_start = 0.0;   ///< [s]
  double push_end = 0.0;     ///< [s]
  std::vector<AgentReference> agents;
};

struct ReferenceOptions {
  AgentKind kind = AgentKind::Omnidirectional;
  double dt = 0.02;                 ///< sample period [s], > 0
  double approach_duration = 4.0;   ///< [s], ≥ 0; 0: start at the contact poses
  /// Default start pose: this far [m] back from the contact, against the agent's initial
  /// direction of motion, with the same heading (a straight approach).
  double approach_distance = 0.1;
  /// Optional explicit start poses, one per agent (world). The approach is then a cubic
  /// Hermite path from the start pose to the contact pose, tangent to both headings.
  std::vector<Pose2> start_poses;
};

/// References for every contact of the configuration. The approach follows the path with a
/// smoothstep time law (at rest at the start, at rest at the contact); the push carries
/// agent_centre rigidly with the object frame. Throws std::invalid_argument for bad options
/// (naming "dt", "approach_duration", "approach_distance", "start_poses").
References makeReferences(const Trajectory& trajectory, const Configuration& configuration,
                          const ReferenceOptions& options = {});

/// The object's pose at reference time t (before push_start: the initial pose).
Pose2 objectPoseAt(const Trajectory& trajectory, const References& references, double t);

/// A correction of the object's commanded pose during the push (object feedback): the agents
/// are placed as if the object were at (x + dx, y + dy, θ + dtheta) of its trajectory's pose;
/// the rates are the correction's time derivatives (they enter the agents' velocities).
struct PoseCorrection {
  double dx = 0.0;           ///< [m], world frame
  double dy = 0.0;           ///< [m]
  double dtheta = 0.0;       ///< [rad], about the object's centre
  double dx_rate = 0.0;      ///< [m/s]
  double dy_rate = 0.0;      ///< [m/s]
  double dtheta_rate = 0.0;  ///< [rad/s]
};

/// An agent's centre in the object frame, recovered from its contact pose (the agent touches
/// the object at its initial pose at push_start).
Vec2 agentOffset(const Trajectory& trajectory, const AgentReference& agent);

/// The object's motion at one instant of the push — all the trajectory evaluations a corrected
/// sample needs, so that callers re-making samples often (object feedback) compute them once.
struct PushInstant {
  double t = 0.0;                 ///< reference time [s]
  double tp = 0.0;                ///< push time t − push_start [s]
  Pose2 pose;                     ///< trajectory pose at tp
  Twist2 velocity;                ///< world-frame twist at tp
  double tp_before = 0.0, tp_after = 0.0;  ///< the heading-rate difference's instants
  Pose2 pose_before, pose_after;
  Twist2 velocity_before, velocity_after;
  double initial_theta = 0.0;     ///< trajectory pose(0).theta
};
PushInstant pushInstant(const Trajectory& trajectory, const References& references, double t);

/// correctedPushSample() from a precomputed instant (t = instant.t, within the push).
ReferenceSample correctedPushSample(const PushInstant& instant, const References& references,
                                    const AgentReference& agent, Vec2 offset, const PoseCorrection& correction,
                                    double theta_near);

/// The agent's reference sample at reference time t in [push_start, push_end], its centre at
/// `offset` in the frame of the object's commanded pose (trajectory pose + correction). For
/// differential drive θ is the direction of motion, unwrapped near `theta_near` (the previous
/// sample's θ). With a zero correction this is exactly makeReferences()' sample at t.
ReferenceSample correctedPushSample(const Trajectory& trajectory, const References& references,
                                    const AgentReference& agent, Vec2 offset, double t,
                                    const PoseCorrection& correction, double theta_near);

}  // namespace pushgrasp::planner
