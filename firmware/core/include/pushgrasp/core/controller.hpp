// The robot application without its link: trajectory buffer, odometry, supervisor and MPC,
// driven at the controller period from the HAL's clock. The link handler (link_handler.hpp)
// turns protocol messages into calls of this class; tests may call it directly.
//
// Each control tick (Controller::tick, due every period_us): read the step counters and
// update odometry; let the supervisor decide; then
//   running  — sample the reference at t, t + T, ..., t + (N-1) T, solve the MPC, command
//              its first input (slew-limited by the acceleration limit);
//   stopping — ramp the wheel speeds to zero at the acceleration limit;
//   otherwise (idle, armed, fault) — wheels at zero.
// Worst-case cost of a tick: one MPC solve (see mpc.hpp) plus N buffer samples.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "pushgrasp/core/mpc.hpp"
#include "pushgrasp/core/odometry.hpp"
#include "pushgrasp/core/supervisor.hpp"
#include "pushgrasp/core/trajectory_buffer.hpp"
#include "pushgrasp/core/types.hpp"
#include "pushgrasp/hal/hal.hpp"
#include "pushgrasp/robot/epuck.hpp"

namespace pushgrasp::core {

/// Everything the host configures (the protocol's Parameters, in the core's units).
struct ControllerParams {
  robot::DriveGeometry geometry = robot::kEpuck;
  MpcConfig mpc{};                         ///< axle_length and max_wheel_speed are derived from geometry
  std::uint32_t reference_period_us = 20000;  ///< time between reference points: 1000 .. 1 000 000
};

enum class ParamsError : std::uint8_t {
  kNone = 0,
  kGeometry,         ///< robot::validate failed
  kReferencePeriod,  ///< reference_period_us out of [1000, 1000000]
  kMpc,              ///< MpcConfig rejected (see Controller::mpcError())
  kBusy,             ///< armed, running or stopping: parameters cannot change now
};

const char* toString(ParamsError error);

/// A telemetry snapshot.
struct ControllerStatus {
  RunState state = RunState::idle;
  StopReason reason = StopReason::none;
  std::uint16_t fault_flags = 0;
  std::size_t buffer_fill = 0;
  std::uint32_t executing_index = 0;
  Pose pose{};
  Real tracking_error{};      ///< |position error| at the last tick (m), 0 unless running
  std::uint32_t cost_q16 = 0;
  std::uint32_t solve_time_us = 0;
  std::uint32_t solve_cycles = 0;
  WheelSpeeds command{};
};

/// √(dx² + dy²) of a position error (|dx|, |dy| ≤ 1 m), computed in Q28 so that errors down to
/// ≈ 0.1 mm are resolved (squaring in Q20 would lose everything below ≈ 1 mm); ≤ 1 ulp of Q20
/// plus 2⁻¹⁴ m from the exact value.
Real errorDistance(Real dx, Real dy);

class Controller {
 public:
  /// buffer and mpc_stages are the caller's storage (capacities); horizon_scratch holds one
  /// ReferenceState per horizon step (size >= mpc_stages.size()).
  Controller(hal::Hal& hal, std::span<ReferencePoint> buffer, std::span<MpcStage> mpc_stages,
             std::span<ReferenceState> horizon_scratch);

  /// Validates and applies parameters (idle or fault only); on success: state idle, buffer
  /// emptied, warm start forgotten. On error nothing changes except the bad_parameters flag.
  ParamsError configure(const ControllerParams& params);
  MpcConfigError mpcError() const { return mpc_error_; }
  const ControllerParams& params() const { return params_; }

  /// Appends reference points (see TrajectoryBuffer::insert).
  InsertResult addReference(std::uint32_t first_index, std::span<const ReferencePoint> points);
  /// Arms a run starting at local time start_us (point 0 is due then). False unless idle,
  /// configured and point 0 buffered.
  bool start(std::uint64_t start_us);
  /// Brake to a stop now.
  void stop();
  /// Finish the buffered reference (no more points will come), then stop.
  void stopAtEnd();
  /// Wheels to zero at once, state fault (acts before returning).
  void emergencyStop();
  /// Blends an external pose into odometry (gain 1 replaces it).
  void correctPose(const Pose& measured, fx::Q16 gain);
  /// Sets the pose estimate (e.g. the start pose of a run) and re-zeroes the counters.
  void setPose(const Pose& pose);

  /// Runs a control tick if one is due at now_us; host_silent is the link watchdog. Returns
  /// true if a tick ran. A run that ended (back to idle or fault) empties the buffer and
  /// sets runEnded() until clearRunEnded().
  bool tick(std::uint64_t now_us, bool host_silent);
  bool runEnded() const { return run_ended_; }
  void clearRunEnded() { run_ended_ = false; }

  ControllerStatus status() const;
  const Supervisor& supervisor() const { return supervisor_; }
  const TrajectoryBuffer& buffer() const { return buffer_; }
  const Odometry& odometry() const { return odometry_; }
  const Mpc& mpc() const { return mpc_; }
  const MpcResult& lastResult() const { return last_result_; }

 private:
  void command(WheelSpeeds speeds);
  WheelSpeeds slew(WheelSpeeds target) const;

  hal::Hal& hal_;
  TrajectoryBuffer buffer_;
  Mpc mpc_;
  std::span<ReferenceState> horizon_;
  Odometry odometry_{};
  Supervisor supervisor_{};
  ControllerParams params_{};
  MpcConfigError mpc_error_ = MpcConfigError::kNone;
  MpcResult last_result_{};
  WheelSpeeds command_{};
  Real max_delta_{};  ///< largest wheel speed change per tick (acceleration limit · T)
  bool ticking_ = false;
  std::uint64_t next_tick_us_ = 0;
  std::uint64_t last_tick_us_ = 0;
  std::uint32_t executing_index_ = 0;
  Real tracking_error_{};
  std::uint32_t solve_time_us_ = 0;
  std::uint32_t solve_cycles_ = 0;
  bool run_ended_ = false;
};

}  // namespace pushgrasp::core
