#include "pushgrasp/core/controller.hpp"

#include <cstdint>

#include "pushgrasp/fx/math.hpp"

namespace pushgrasp::core {
namespace {

bool inRun(RunState s) { return s == RunState::armed || s == RunState::running || s == RunState::stopping; }

}  // namespace

const char* toString(ParamsError error) {
  switch (error) {
    case ParamsError::kNone:
      return "ok";
    case ParamsError::kGeometry:
      return "robot geometry out of range";
    case ParamsError::kReferencePeriod:
      return "reference_period_us out of [1000, 1000000]";
    case ParamsError::kMpc:
      return "controller settings out of range";
    case ParamsError::kBusy:
      return "parameters cannot change while armed, running or stopping";
  }
  return "?";
}

Controller::Controller(hal::Hal& hal, std::span<ReferencePoint> buffer, std::span<MpcStage> mpc_stages,
                       std::span<ReferenceState> horizon_scratch)
    : hal_(hal), buffer_(buffer, 20000), mpc_(mpc_stages), horizon_(horizon_scratch) {
  // Not configured until the host sends parameters; the odometry starts at the origin.
  odometry_.reset(Pose{}, hal_.readStepCounts());
}

ParamsError Controller::configure(const ControllerParams& params) {
  if (inRun(supervisor_.state())) {
    return ParamsError::kBusy;
  }
  if (robot::validate(params.geometry) != robot::GeometryError::kNone) {
    supervisor_.rejectConfiguration();
    return ParamsError::kGeometry;
  }
  if (params.reference_period_us < 1000 || params.reference_period_us > 1000000) {
    supervisor_.rejectConfiguration();
    return ParamsError::kReferencePeriod;
  }
  const Odometry geometry_odometry(params.geometry);
  MpcConfig mpc = params.mpc;
  mpc.axle_length = Real::ratio(params.geometry.axle_length_um, 1000000);
  mpc.max_wheel_speed = geometry_odometry.toMetresPerSecond(params.geometry.max_wheel_speed_steps_per_s);
  if (mpc.horizon > horizon_.size()) {
    mpc_error_ = MpcConfigError::kHorizon;
    supervisor_.rejectConfiguration();
    return ParamsError::kMpc;
  }
  mpc_error_ = mpc_.configure(mpc);
  if (mpc_error_ != MpcConfigError::kNone) {
    supervisor_.rejectConfiguration();
    return ParamsError::kMpc;
  }
  params_ = params;
  params_.mpc = mpc;
  odometry_.setGeometry(params.geometry);
  buffer_.reset(params.reference_period_us);
  supervisor_.configure();
  std::int64_t delta_steps = fx::detail::roundDiv(
      std::int64_t{params.geometry.max_wheel_accel_steps_per_s2} * mpc.period_us, 1000000);
  delta_steps = delta_steps < 1 ? 1 : delta_steps;
  max_delta_ = odometry_.toMetresPerSecond(static_cast<std::int32_t>(delta_steps));
  command(WheelSpeeds{});
  return ParamsError::kNone;
}

InsertResult Controller::addReference(std::uint32_t first_index, std::span<const ReferencePoint> points) {
  return buffer_.insert(first_index, points);
}

bool Controller::start(std::uint64_t start_us) {
  const bool have_first = buffer_.size() > 0 && buffer_.firstHeldIndex() == 0;
  return supervisor_.start(start_us, have_first);
}

void Controller::stop() {
  const RunState before = supervisor_.state();
  supervisor_.stop();
  if (before == RunState::armed && supervisor_.state() == RunState::idle) {
    buffer_.reset(buffer_.periodUs());
    run_ended_ = true;
  }
}

void Controller::stopAtEnd() {
  const RunState s = supervisor_.state();
  if (s == RunState::armed || s == RunState::running) {
    buffer_.close();
    supervisor_.stopAtEnd();
  }
}

void Controller::emergencyStop() {
  const RunState before = supervisor_.state();
  supervisor_.emergencyStop();
  command(WheelSpeeds{});
  hal_.setFaultLed(true);
  if (inRun(before)) {
    buffer_.reset(buffer_.periodUs());
    run_ended_ = true;
  }
}

void Controller::correctPose(const Pose& measured, fx::Q16 gain) { odometry_.correct(measured, gain); }

void Controller::setPose(const Pose& pose) { odometry_.reset(pose, hal_.readStepCounts()); }

void Controller::command(WheelSpeeds speeds) {
  command_ = speeds;
  const std::int32_t limit = params_.geometry.max_wheel_speed_steps_per_s;
  const auto steps = [&](Real v) {
    const std::int32_t s = odometry_.toStepsPerSecond(v);
    return s > limit ? limit : (s < -limit ? -limit : s);
  };
  hal_.setWheelSpeeds(steps(speeds.left), steps(speeds.right));
}

WheelSpeeds Controller::slew(WheelSpeeds target) const {
  const auto step = [&](Real from, Real to) { return from + fx::clamp(to - from, -max_delta_, max_delta_); };
  return {step(command_.left, target.left), step(command_.right, target.right)};
}

Real errorDistance(Real dx, Real dy) {
  const fx::Q<28> x = dx.as<28>(), y = dy.as<28>();
  return fx::sqrt(x * x + y * y).as<20>();
}

bool Controller::tick(std::uint64_t now_us, bool host_silent) {
  if (!ticking_) {
    ticking_ = true;
    next_tick_us_ = now_us;
    last_tick_us_ = now_us;
  }
  if (now_us < next_tick_us_) {
    return false;
  }
  const std::uint32_t period = params_.mpc.period_us;
  const auto dt = static_cast<std::uint32_t>(now_us - last_tick_us_ > 0xFFFFFFFFU ? 0xFFFFFFFFU : now_us - last_tick_us_);
  last_tick_us_ = now_us;
  next_tick_us_ += period;
  if (next_tick_us_ <= now_us) {
    next_tick_us_ = now_us + period;  // fell behind: skip the missed ticks
  }
  odometry_.update(hal_.readStepCounts(), dt);

  const RunState before = supervisor_.state();
  const std::int64_t t_rel = static_cast<std::int64_t>(now_us) - static_cast<std::int64_t>(supervisor_.startTimeUs());
  const bool active = before == RunState::running || before == RunState::armed;
  const Sample now_ref = buffer_.sample(t_rel);
  const bool missing = active && t_rel >= 0 && now_ref.status == SampleStatus::kMissing;
  const bool finished = active && t_rel >= 0 && buffer_.finishedAt(t_rel);
  const bool stopped = command_.left == Real{} && command_.right == Real{};
  supervisor_.tick(now_us, host_silent, missing, finished, stopped);
  const RunState after = supervisor_.state();

  tracking_error_ = Real{};
  if (after == RunState::running) {
    if (before != RunState::running) {
      mpc_.reset();
    }
    const std::uint16_t n = params_.mpc.horizon;
    for (std::uint16_t k = 0; k < n; ++k) {
      horizon_[k] = buffer_.sample(t_rel + std::int64_t{k} * period).state;
    }
    const std::uint32_t c0 = hal_.cycleCounter();
    const std::uint64_t t0 = hal_.nowUs();
    last_result_ = mpc_.solve(odometry_.pose(), horizon_.first(n));
    solve_cycles_ = hal_.cycleCounter() - c0;
    const std::uint64_t t1 = hal_.nowUs();
    solve_time_us_ = static_cast<std::uint32_t>(t1 - t0 > 0xFFFFFFFFU ? 0xFFFFFFFFU : t1 - t0);
    const Pose& e = mpc_.initialError();
    tracking_error_ = errorDistance(e.x, e.y);
    if (last_result_.saturated) {
      supervisor_.flag(proto::fault::wheel_saturation);
    }
    command(slew(last_result_.command));
    buffer_.releaseBefore(t_rel);
    executing_index_ = static_cast<std::uint32_t>(t_rel / buffer_.periodUs());
  } else if (after == RunState::stopping) {
    command(slew(WheelSpeeds{}));
  } else {
    command(WheelSpeeds{});
  }
  if (inRun(before) && !inRun(after)) {
    buffer_.reset(buffer_.periodUs());
    run_ended_ = true;
  }
  hal_.setFaultLed(after == RunState::fault);
  return true;
}

ControllerStatus Controller::status() const {
  ControllerStatus s;
  s.state = supervisor_.state();
  s.reason = supervisor_.reason();
  s.fault_flags = supervisor_.faultFlags();
  s.buffer_fill = buffer_.size();
  s.executing_index = executing_index_;
  s.pose = odometry_.pose();
  s.tracking_error = tracking_error_;
  s.cost_q16 = last_result_.cost_q16;
  s.solve_time_us = solve_time_us_;
  s.solve_cycles = solve_cycles_;
  s.command = command_;
  return s;
}

}  // namespace pushgrasp::core
