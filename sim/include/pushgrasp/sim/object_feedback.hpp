// Object feedback (the method's future work): with an external measurement of the object's pose
// during the push — from the emulator's world, or motion capture over UDP / stdin
// (link::PoseInput) — the host corrects the robots' references while it streams them.
//
// LAW. The error is the object's nominal pose at the measurement's time minus the measured
// pose, e = q_ref(t_m) − q_m (position in the world frame, angle wrapped). A PI law gives the
// correction of the object's commanded pose, Δ = K_p e + K_i ∫e dt (each part of Δ saturated,
// the integral clamped so that K_i ∫e stays within the saturation: no wind-up). The robots'
// references are then placed rigidly around the commanded pose q_ref(t) + Δ
// (planner::correctedPushSample): an object that lags is pushed further, one that turned is
// turned back by the formation turning the other way.
//
// STREAMING. Only reference points never sent can change (link::Fleet::updateReference). The
// fleet streams at most FleetConfig::max_ahead_points ahead of what each robot executes
// (requiredAheadPoints(): the MPC horizon plus slack), so a correction reaches the robots about
// that many reference periods later. One correction schedule Δ_k per reference index is shared
// by all robots (the formation stays rigid even when one robot's stream lags another's); from
// the first index no robot holds it moves towards the law's target with bounded rate and acceleration
// (max_rate, max_accel; max_angle_rate, max_angle_accel), braking before it, so positions,
// velocities and — for differential drive — headings stay continuous.
//
// BAD INPUT. A pose farther than gate / gate_angle from the reference is rejected as an outlier
// (counted, an event), so is one already older than `timeout` when it arrives (stale); with no
// accepted pose for `timeout` during the push the correction is held where it is (an event
// "lost", and "resumed" when poses come back). Poses never stop the team; a corrected point
// that the wire format cannot carry makes superviseMission() e-stop it (no robot gets a
// partial update). Options whose worst-case speed leaves the wire range are refused up front.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pushgrasp/link/fleet.hpp"
#include "pushgrasp/planner/reference.hpp"
#include "pushgrasp/planner/scenario.hpp"
#include "pushgrasp/sim/world.hpp"

namespace pushgrasp::sim {

struct Mission;

struct ObjectFeedbackOptions {
  double position_gain = 0.0;       ///< K_p on the position error [m/m]
  double position_integral = 0.5;   ///< K_i on the position error [1/s]
  double angle_gain = 0.0;          ///< K_p on the angle error [rad/rad]
  double angle_integral = 0.5;      ///< K_i on the angle error [1/s]
  double max_offset = 0.01;         ///< |Δ position| saturation [m]
  double max_angle = 0.2;           ///< |Δθ| saturation [rad]
  double max_rate = 0.02;           ///< how fast Δx and Δy may each change along the reference [m/s]
  double max_angle_rate = 0.2;      ///< how fast Δθ may change [rad/s]
  double max_accel = 0.2;           ///< how fast that rate may change [m/s²]
  double max_angle_accel = 2.0;     ///< [rad/s²]
  double gate = 0.15;               ///< a pose farther than this from the reference is an outlier [m]
  double gate_angle = 0.8;          ///< ... or turned farther than this [rad]
  double timeout = 0.5;             ///< no accepted pose this long during the push: hold Δ [s]
  /// Anti-windup: while a running robot reports a tracking error above this (it cannot follow
  /// its reference: wheel saturation, a stalled motor) the integral is held, so the team is not
  /// asked for ever more than it can give. (Relaxing it instead measurably worsened the push.)
  double saturation_error = 0.02;   ///< [m]

  /// Throws std::invalid_argument naming the field and its allowed range.
  void validate() const;
};

struct ObjectFeedbackSummary {
  std::uint64_t poses = 0;          ///< measurements observed
  std::uint64_t used = 0;           ///< accepted during the push
  std::uint64_t outside_push = 0;   ///< before the push or after its end (ignored)
  std::uint64_t rejected = 0;       ///< beyond the gate, not finite, out of order or stale
  std::uint64_t losses = 0;         ///< times the feedback was lost (timeout)
  std::uint64_t saturations = 0;    ///< times a robot lagged its reference (anti-windup engaged)
  std::uint64_t points_rewritten = 0;
  double max_offset = 0.0;          ///< largest |Δ position| sent to a robot [m]
  double max_angle = 0.0;           ///< largest |Δθ| sent to a robot [rad]
  double max_error = 0.0;           ///< largest accepted position error [m]
};

/// The smallest FleetConfig::max_ahead_points that keeps every robot's MPC horizon inside
/// its buffer: horizon × controller period / reference period, plus 16 points of slack for
/// chunk and acknowledgement latency. Throws std::invalid_argument for an empty mission.
std::uint16_t requiredAheadPoints(const Mission& mission);

class ObjectFeedback {
 public:
  /// For a plan's references (differential drive or omnidirectional) and the mission made of
  /// them (same robots, same order). Throws std::invalid_argument for bad options or a mission
  /// that does not match the plan.
  ObjectFeedback(const planner::Plan& plan, const Mission& mission, ObjectFeedbackOptions options = {});

  /// A measurement of the object's pose at reference time t (s since the team's start, the
  /// measurement's own time, i.e. receipt time minus its age); `age` = how old it is now [s]
  /// (older than options.timeout: rejected as stale).
  void observe(double t, const Pose2& pose, double age = 0.0);

  /// Rewrites the robots' unsent reference points from the current correction. Call every
  /// supervision round while the team runs; `t` is the reference time now.
  void apply(link::Fleet& fleet, double t);

  /// The correction streamed at reference index k (zero before any feedback).
  planner::PoseCorrection correctionAt(std::size_t k) const;
  const ObjectFeedbackSummary& summary() const { return summary_; }
  const ObjectFeedbackOptions& options() const { return options_; }

  /// Events ("object feedback lost …", "pose rejected …"), with the reference time.
  std::function<void(double t, const std::string& what)> on_event;

 private:
  struct Delta {
    double dx = 0.0, dy = 0.0, dtheta = 0.0;
  };
  void event(double t, const std::string& what);
  Delta target() const;

  const planner::Plan& plan_;
  ObjectFeedbackOptions options_;
  std::vector<std::uint8_t> nodes_;
  std::vector<planner::Vec2> offsets_;
  std::vector<planner::PushInstant> instants_;  ///< per reference index from push_first_
  std::size_t points_ = 0;            ///< reference length (longest robot)
  std::size_t push_first_ = 0;        ///< first index at or after push_start
  std::vector<Delta> schedule_;       ///< Δ per reference index
  std::size_t committed_ = 0;         ///< schedule_ below this may already be on a robot
  std::size_t computed_end_ = 0;      ///< schedule_ computed (and written) up to here
  std::size_t stats_upto_ = 0;        ///< summary maxima taken over schedule_ below this
  bool dirty_ = false;                ///< a new target since the last apply
  // PI state
  double ex_ = 0.0, ey_ = 0.0, etheta_ = 0.0;   ///< latest accepted error
  double ix_ = 0.0, iy_ = 0.0, itheta_ = 0.0;   ///< integrals of the error
  double last_t_ = 0.0;
  bool have_pose_ = false;
  bool lost_ = false;
  bool rejecting_ = false;            ///< the latest pose was rejected (one event per streak)
  bool saturated_ = false;            ///< a robot lags its reference (anti-windup)
  ObjectFeedbackSummary summary_;
};

}  // namespace pushgrasp::sim
