// Missions: a plan's per-robot references turned into what a host streams (parameters and
// wire reference points), the supervision of a run through a link::Fleet — the same code
// for emulated robots (`pushgrasp demo`) and real ones (`pushgrasp drive`) — and the
// emulated run of a plan with the method's metrics (success, δ, E, deviation, tracking).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "pushgrasp/link/candump_log.hpp"
#include "pushgrasp/link/fleet.hpp"
#include "pushgrasp/link/memory_bus.hpp"
#include "pushgrasp/planner/scenario.hpp"
#include "pushgrasp/proto/messages.hpp"
#include "pushgrasp/sim/emulated_robot.hpp"
#include "pushgrasp/sim/object_feedback.hpp"

namespace pushgrasp::sim {

/// What the host streams to one robot.
struct RobotMission {
  std::uint8_t node = 1;
  proto::Parameters parameters{};
  std::vector<proto::ReferencePoint> reference;  ///< point k due at start + k·reference_period
  Pose2 start;                                   ///< where the robot stands at the start (world)
};

struct Mission {
  std::vector<RobotMission> robots;
  double reference_period = 0.02;  ///< s
  double push_start = 0.0;         ///< s after the start: end of the approach
  double push_end = 0.0;           ///< s after the start: end of the reference
};

/// A reference sample in the wire format (Q16 m, Q13 rad wrapped to [−π, π], Q15 m/s,
/// Q12 rad/s, rounded to nearest). Throws std::invalid_argument naming `where` and the field
/// if a value does not fit (|x|, |y| ≥ 128 m, |v| ≥ 1 m/s, |ω| ≥ 8 rad/s).
proto::ReferencePoint toWirePoint(const planner::ReferenceSample& sample, const std::string& where);

/// The mission of a plan with differential-drive references: robot k gets nodes[k] (nodes
/// empty: 1, 2, …), `base` parameters with reference_period_us from the references' dt.
/// Throws std::invalid_argument naming the problem (no references, kind not differential
/// drive, node count ≠ robot count, a node outside [1, 127] or used twice, dt not a whole
/// number of microseconds in [1 ms, 65 ms]).
Mission missionFromPlan(const planner::Plan& plan, std::span<const std::uint8_t> nodes = {},
                        const proto::Parameters& base = {});

struct SuperviseOptions {
  /// Called between fleet service rounds: advance simulated time (emulator) or wait a little
  /// for input (real links). Required.
  std::function<void()> idle;
  /// Polled every round; true: e-stop the team (Ctrl-C).
  std::function<bool()> interrupted;
  /// Called every round with the fleet (live status display).
  std::function<void(const link::Fleet&)> on_round;
  std::uint64_t connect_timeout_us = 10'000'000;  ///< handshake, parameters and prefill
  std::uint64_t pose_timeout_us = 3'000'000;      ///< start poses confirmed by telemetry
  std::uint64_t end_margin_us = 5'000'000;        ///< beyond the reference's duration
  double pose_tolerance = 0.002;                  ///< m, confirmed start pose
  std::uint64_t silence_timeout_us = 1'000'000;   ///< a robot silent this long after its stop request: failure
  /// Optional object feedback: applied every round while the team runs (the fleet must have
  /// max_ahead_points set); the caller feeds it poses (idle / on_round). Its events join
  /// MissionOutcome::events.
  ObjectFeedback* object_feedback = nullptr;
};

/// Per-robot telemetry summary over the run (the robot's own estimates).
struct RobotTelemetry {
  std::uint8_t node = 0;
  std::string phase;
  std::size_t reports = 0;
  double max_tracking_error = 0.0;  ///< m, Status.tracking_error while running
  double mean_tracking_error = 0.0;
  std::uint32_t max_solve_time_us = 0;
  std::uint16_t fault_flags = 0;     ///< OR over the run
  std::string last_state;
  std::string last_stop_reason;
};

struct MissionOutcome {
  bool completed = false;          ///< every robot executed its whole reference and stopped
  bool emergency_stopped = false;  ///< the team was e-stopped (fault, silence or interrupt)
  bool interrupted = false;
  bool all_stopped = false;        ///< after an e-stop: every robot acknowledged it or reported a stop
  std::string failure;             ///< first failure, empty if none
  std::uint64_t start_time_us = 0; ///< bus time of reference point 0 (0: never started)
  std::uint64_t end_time_us = 0;
  std::vector<RobotTelemetry> robots;
  std::vector<std::string> events; ///< fleet events, "t=…s node N: …"
  std::string report;              ///< link::Fleet::report() at the end
};

/// Supervises a whole run: adds the robots, handshakes and uploads parameters, streams the
/// references (prefill), gives each robot its start pose (ExternalPose, repeated until its
/// telemetry confirms it), starts the team at a common bus time, streams the rest, asks for
/// a stop at the end of the reference once every point is buffered, and waits until every
/// robot reports the end of its reference. Any robot's failure (a fault, a stop it did not
/// ask for, silence), a timeout or `interrupted` e-stops the whole team and waits until
/// every robot acknowledged (or e-stop's duration passed). Never throws for robot
/// behaviour; link::LinkError propagates (a transport that went away).
MissionOutcome superviseMission(link::Fleet& fleet, const Mission& mission, const SuperviseOptions& options);

// ---------------------------------------------------------------------------------------------
// Emulated runs

/// The emulator's stand-in for motion capture: the object's true pose sampled at a rate, with
/// Gaussian noise (seeded) and a delivery latency; it may fail (stop sending) during the push.
struct PoseSensorOptions {
  double rate_hz = 50.0;
  double latency = 0.01;          ///< s between capture and delivery to the host
  double position_noise = 0.0005; ///< m, standard deviation per axis
  double angle_noise = 0.002;     ///< rad
  std::uint64_t seed = 1;
  double fails_at = -1.0;         ///< s after the start: no more poses (negative: never)
};

/// The emulator's motion capture (runEmulatedMission, `pushgrasp drive --object-pose sim`):
/// call step() after every emulator step; once the team has a start time it captures the
/// object's pose every 1/rate_hz, and hands each capture to the feedback `latency` later.
class EmulatedPoseSensor {
 public:
  /// Throws std::invalid_argument naming the allowed ranges.
  explicit EmulatedPoseSensor(const PoseSensorOptions& options);
  /// start_us: the team's start on the bus clock (0: not started, nothing captured).
  void step(const Emulator& emulator, std::uint64_t start_us, ObjectFeedback& feedback);

 private:
  struct Capture {
    std::uint64_t deliver_us;
    double t;  ///< reference time of the capture
    Pose2 pose;
  };
  PoseSensorOptions options_;
  std::uint64_t period_us_;
  std::uint64_t latency_us_;
  std::uint64_t next_us_ = 0;
  std::deque<Capture> captures_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_noise_{0.0, 1.0};
};

struct EmulatedMissionOptions {
  EmulatorDef emulator;                ///< world and bus settings; object and robots are filled in
  link::FleetConfig fleet{};
  double stall_force = 1.5;            ///< N per robot (EmulatedRobotDef::stall_force)
  double robot_mass = 0.15;            ///< kg
  bool free_ring = false;              ///< EmulatedRobotDef::free_ring
  /// Friction between the robots' bumpers and the object in the emulator (nullopt: the
  /// scenario's contact_friction). A turning robot rubs the object at its contact with this
  /// coefficient (see sim/EMULATOR.md, "Bumper friction").
  std::optional<double> contact_friction;
  double contact_tolerance = 0.003;    ///< m: contact kept while the gap is at most this
  std::string log_path;                ///< candump log of every frame the host sends and receives (empty: none)
  /// Robot index whose transmitter dies at `silence_at` s after the start (nullopt: none).
  std::optional<std::size_t> silent_robot;
  double silence_at = 0.0;
  bool record_trace = true;
  /// Object feedback from the emulator's world through `pose_sensor` (nullopt: none). Sets
  /// fleet.max_ahead_points to requiredAheadPoints() if it is 0.
  std::optional<ObjectFeedbackOptions> object_feedback;
  PoseSensorOptions pose_sensor{};
};

struct RobotOutcome {
  std::uint8_t node = 0;
  bool kept_contact = true;
  double contact_fraction = 1.0;
  double max_gap = 0.0;             ///< m, during the push
  double work = 0.0;                ///< J, during the push
  double path_length = 0.0;         ///< m, during the push
  double mean_force = 0.0;          ///< N, work / path_length
  double max_tracking_error = 0.0;  ///< m, true position vs reference while its core runs
  double rms_tracking_error = 0.0;  ///< m
  double final_pose_error = 0.0;    ///< m, at the end
  double skipped_steps = 0.0;
  RobotTelemetry telemetry;
};

struct EmulatedMissionResult {
  MissionOutcome mission;
  bool success = false;          ///< completed and every robot kept contact during the push
  double delta = 0.0;            ///< Eq. 2 over the push
  double E = 0.0;                ///< Eq. 3 over the push, N
  double max_deviation = 0.0;    ///< m, object vs its reference path during the push
  double mean_deviation = 0.0;   ///< m
  double final_error = 0.0;      ///< m, object position error at push_end
  double final_angle_error = 0.0;///< rad
  double simulated_time = 0.0;   ///< s, whole emulation
  std::size_t steps = 0;
  std::vector<RobotOutcome> robots;
  link::MemoryBusCounters bus{};
  link::ChannelCounters channel{};
  std::uint64_t frames_logged = 0;
  /// Reference time (s since start; negative before it) per trace row, and the rows.
  std::vector<double> trace_time;
  std::vector<EmulatorSample> trace;
  std::vector<Pose2> object_reference;  ///< per trace row
  std::vector<std::vector<Eigen::Vector2d>> robot_reference;  ///< per trace row, per robot (as streamed)
  std::optional<ObjectFeedbackSummary> feedback;  ///< with object feedback
  /// With object feedback: the correction streamed for each trace row's reference time.
  std::vector<planner::PoseCorrection> trace_correction;
};

/// The emulator of a plan's mission: options.emulator with the plan's object at its initial
/// pose and one e-puck (node, start pose, the scenario's agent radius, options' mass and
/// stall force) per mission robot.
EmulatorDef emulatorForPlan(const planner::Plan& plan, const Mission& mission, const EmulatedMissionOptions& options);

/// Runs a plan (differential-drive references) on emulated robots: robots at their start
/// poses, the object at its initial pose, a host Fleet on the emulated bus supervising with
/// superviseMission(). Deterministic for a given plan and options.
EmulatedMissionResult runEmulatedMission(const planner::Plan& plan, const EmulatedMissionOptions& options = {});

}  // namespace pushgrasp::sim
