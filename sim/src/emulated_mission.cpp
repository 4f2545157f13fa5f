#include "pushgrasp/sim/emulated_mission.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include "pushgrasp/core/core.hpp"
#include "pushgrasp/planner/reference.hpp"
#include "pushgrasp/sim/planned_push.hpp"

namespace pushgrasp::sim {
namespace {

double wrapped(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

std::int32_t toFixed(double value, double scale, double limit, const std::string& where, const char* field) {
  if (!std::isfinite(value) || std::abs(value) >= limit) {
    std::ostringstream s;
    s << where << "." << field << " = " << value << " does not fit the wire format (|value| < " << limit << ")";
    throw std::invalid_argument(s.str());
  }
  return static_cast<std::int32_t>(std::lround(value * scale));
}

double q16(std::int32_t raw) { return static_cast<double>(raw) / 65536.0; }
double q13(std::int32_t raw) { return static_cast<double>(raw) / 8192.0; }

struct TelemetryAccumulator {
  std::size_t reports = 0;
  std::size_t running_reports = 0;
  double max_error = 0.0;
  double sum_error = 0.0;
  std::uint32_t max_solve = 0;
  std::uint16_t flags = 0;
  std::uint64_t last_us = 0;
};

}  // namespace

proto::ReferencePoint toWirePoint(const planner::ReferenceSample& s, const std::string& where) {
  proto::ReferencePoint p;
  p.x_m_q16 = toFixed(s.x, 65536.0, 128.0, where, "x");
  p.y_m_q16 = toFixed(s.y, 65536.0, 128.0, where, "y");
  p.theta_rad_q13 = static_cast<std::int16_t>(toFixed(wrapped(s.theta), 8192.0, 4.0, where, "theta"));
  p.v_m_per_s_q15 = static_cast<std::int16_t>(toFixed(s.v, 32768.0, 1.0, where, "v"));
  p.omega_rad_per_s_q12 = static_cast<std::int16_t>(toFixed(s.omega, 4096.0, 8.0, where, "omega"));
  return p;
}

Mission missionFromPlan(const planner::Plan& plan, std::span<const std::uint8_t> nodes, const proto::Parameters& base) {
  const planner::References& refs = plan.references;
  if (refs.agents.empty()) throw std::invalid_argument("plan: no references (no configuration was chosen)");
  if (refs.kind != planner::AgentKind::DifferentialDrive)
    throw std::invalid_argument("plan: references are not differential_drive (robots need x, y, theta, v, omega)");
  if (!nodes.empty() && nodes.size() != refs.agents.size())
    throw std::invalid_argument("nodes: " + std::to_string(nodes.size()) + " given for " +
                                std::to_string(refs.agents.size()) + " robots in the plan");
  const double period_us = refs.dt * 1e6;
  if (!(period_us >= 1000.0 && period_us <= 65000.0) || std::abs(period_us - std::round(period_us)) > 1e-6)
    throw std::invalid_argument("plan: references.dt must be a whole number of microseconds in [0.001, 0.065] s");
  Mission m;
  m.reference_period = refs.dt;
  m.push_start = refs.push_start;
  m.push_end = refs.push_end;
  std::set<int> used;
  for (std::size_t k = 0; k < refs.agents.size(); ++k) {
    RobotMission r;
    r.node = nodes.empty() ? static_cast<std::uint8_t>(k + 1) : nodes[k];
    if (r.node < 1 || r.node > 127) throw std::invalid_argument("nodes: " + std::to_string(r.node) + " is outside [1, 127]");
    if (!used.insert(r.node).second) throw std::invalid_argument("nodes: " + std::to_string(r.node) + " is used twice");
    r.parameters = base;
    r.parameters.reference_period_us = static_cast<std::uint16_t>(std::lround(period_us));
    const auto& a = refs.agents[k];
    if (a.samples.size() > 65535) throw std::invalid_argument("plan: a reference has more than 65535 points");
    r.reference.reserve(a.samples.size());
    for (std::size_t i = 0; i < a.samples.size(); ++i)
      r.reference.push_back(
          toWirePoint(a.samples[i], "plan.references[" + std::to_string(k) + "].samples[" + std::to_string(i) + "]"));
    r.start = {a.samples.front().x, a.samples.front().y, wrapped(a.samples.front().theta)};
    m.robots.push_back(std::move(r));
  }
  return m;
}

MissionOutcome superviseMission(link::Fleet& fleet, const Mission& mission, const SuperviseOptions& opt) {
  if (!opt.idle) throw std::invalid_argument("superviseMission: options.idle must be set");
  MissionOutcome out;
  fleet.setIdleHook(opt.idle);
  std::map<std::uint8_t, TelemetryAccumulator> tel;
  // Events as "t=<bus time>s <who>: <what>".
  const auto record = [&](const std::string& who, const std::string& what) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(3);
    s << "t=" << static_cast<double>(fleet.now()) * 1e-6 << "s " << who << ": " << what;
    out.events.push_back(s.str());
  };
  fleet.on_event = [&](std::uint8_t node, const std::string& what) {
    record(node == proto::kBroadcastNode ? std::string("all") : "node " + std::to_string(node), what);
  };
  fleet.on_status = [&](std::uint8_t node, const proto::StatusReport& st) {
    TelemetryAccumulator& a = tel[node];
    ++a.reports;
    a.last_us = fleet.now();
    a.flags = static_cast<std::uint16_t>(a.flags | st.fault_flags);
    if (st.state == proto::RobotState::running) {
      const double e = q16(st.tracking_error_m_q16);
      ++a.running_reports;
      a.sum_error += e;
      a.max_error = std::max(a.max_error, e);
      a.max_solve = std::max<std::uint32_t>(a.max_solve, st.mpc_solve_time_us);
    }
  };
  if (opt.object_feedback) {
    opt.object_feedback->on_event = [&](double t, const std::string& what) {
      std::ostringstream who;
      who.setf(std::ios::fixed);
      who.precision(3);
      who << "object (reference time " << t << " s)";
      record(who.str(), what);
    };
  }
  std::size_t longest = 0;
  for (const RobotMission& r : mission.robots) {
    fleet.addRobot(r.node, r.parameters, r.reference);
    longest = std::max(longest, r.reference.size());
  }
  const auto duration_us = static_cast<std::uint64_t>(std::llround(static_cast<double>(longest) * mission.reference_period * 1e6));

  enum class Phase { connecting, posing, starting, running, ending, estopping, done };
  Phase phase = Phase::connecting;
  const auto phaseName = [](Phase p) {
    switch (p) {
      case Phase::connecting: return "connecting (handshake, parameters, prefill)";
      case Phase::posing: return "setting start poses";
      case Phase::starting: return "starting";
      case Phase::running: return "running";
      case Phase::ending: return "finishing the reference";
      default: return "stopping";
    }
  };
  std::uint64_t deadline = fleet.now() + opt.connect_timeout_us;
  std::uint64_t estop_deadline = 0;
  std::map<std::uint8_t, std::uint64_t> pose_sent;
  std::set<std::uint8_t> pose_confirmed;
  std::uint64_t stop_requested_us = 0;

  while (phase != Phase::done) {
    fleet.service();
    if (opt.on_round) opt.on_round(fleet);
    const std::uint64_t now = fleet.now();
    if (phase != Phase::estopping) {
      std::string why;
      if (opt.interrupted && opt.interrupted()) {
        why = "interrupted by the operator (Ctrl-C)";
        out.interrupted = true;
      } else if (fleet.anyFailed()) {
        for (const std::uint8_t n : fleet.nodes())
          if (fleet.robot(n).phase == link::RobotPhase::failed && why.empty())
            why = "node " + std::to_string(n) + " failed: " + fleet.robot(n).failure;
      } else if (now > deadline) {
        why = std::string("timeout while ") + phaseName(phase);
      } else if (phase == Phase::ending) {
        // After the end-of-run stop the fleet no longer watches the robots: do it here.
        for (const RobotMission& r : mission.robots) {
          const auto& s = fleet.robot(r.node);
          const std::uint64_t heard = std::max(fleet.channel().lastFrameUs(r.node), tel[r.node].last_us);
          if (now - heard > opt.silence_timeout_us && why.empty())
            why = "node " + std::to_string(r.node) + " silent for " + std::to_string((now - heard) / 1000) + " ms";
          if (s.last_status && why.empty()) {
            const auto& st = *s.last_status;
            const bool bad = st.state == proto::RobotState::fault ||
                             (st.state == proto::RobotState::stopping &&
                              st.stop_reason != proto::StopReason::end_of_reference &&
                              st.stop_reason != proto::StopReason::host_stop);
            if (bad)
              why = "node " + std::to_string(r.node) + " reports " + proto::toString(st.state) + " (" +
                    proto::toString(st.stop_reason) + ")";
          }
        }
      }
      if (!why.empty()) {
        out.failure = why;
        out.emergency_stopped = true;
        if (!fleet.emergencyStopped()) fleet.requestEmergencyStop(out.interrupted ? 1 : 2);
        phase = Phase::estopping;
        estop_deadline = now + 1'000'000;
      }
    }
    switch (phase) {
      case Phase::connecting:
        if (fleet.allReady()) {
          phase = Phase::posing;
          deadline = now + opt.pose_timeout_us;
        }
        break;
      case Phase::posing:
        for (const RobotMission& r : mission.robots) {
          if (pose_confirmed.contains(r.node)) continue;
          const auto& s = fleet.robot(r.node);
          if (s.last_status && pose_sent.contains(r.node)) {
            const auto& st = *s.last_status;
            const double d = std::hypot(q16(st.x_m_q16) - r.start.x, q16(st.y_m_q16) - r.start.y);
            const double a = std::abs(wrapped(q13(st.theta_rad_q13) - r.start.theta));
            if (d <= opt.pose_tolerance && a <= 0.01) {
              pose_confirmed.insert(r.node);
              continue;
            }
          }
          if (!pose_sent.contains(r.node) || now - pose_sent[r.node] >= 100'000) {
            proto::ExternalPose p;
            p.pose_time_us = now;
            p.x_m_q16 = static_cast<std::int32_t>(std::lround(r.start.x * 65536.0));
            p.y_m_q16 = static_cast<std::int32_t>(std::lround(r.start.y * 65536.0));
            p.theta_rad_q13 = static_cast<std::int16_t>(std::lround(wrapped(r.start.theta) * 8192.0));
            fleet.channel().send(r.node, p);
            pose_sent[r.node] = now;
          }
        }
        if (pose_confirmed.size() == mission.robots.size()) {
          fleet.requestStart();
          phase = Phase::starting;
          deadline = now + 3'000'000;
        }
        break;
      case Phase::starting:
        if (fleet.allStarted()) {
          out.start_time_us = fleet.startTimeUs();
          phase = Phase::running;
          deadline = out.start_time_us + duration_us + opt.end_margin_us;
        }
        break;
      case Phase::running: {
        if (opt.object_feedback) {
          try {
            opt.object_feedback->apply(fleet, (static_cast<double>(now) - static_cast<double>(out.start_time_us)) * 1e-6);
          } catch (const std::exception& e) {  // a corrected point the wire cannot carry: stop safely
            out.failure = std::string("object feedback: ") + e.what();
            out.emergency_stopped = true;
            fleet.requestEmergencyStop(2);
            phase = Phase::estopping;
            estop_deadline = now + 1'000'000;
            break;
          }
        }
        bool all_buffered = true;
        for (const RobotMission& r : mission.robots)
          all_buffered = all_buffered && fleet.robot(r.node).acked_points >= r.reference.size();
        if (all_buffered) {
          fleet.requestStop(proto::StopMode::end_of_run);
          stop_requested_us = now;
          phase = Phase::ending;
        }
        break;
      }
      case Phase::ending: {
        bool all_done = true;
        for (const RobotMission& r : mission.robots) {
          const auto& s = fleet.robot(r.node);
          const bool ended = s.phase == link::RobotPhase::finished ||
                             (s.last_status && tel[r.node].last_us > stop_requested_us &&
                              s.last_status->state == proto::RobotState::idle &&
                              s.last_status->stop_reason == proto::StopReason::end_of_reference);
          all_done = all_done && ended;
        }
        if (all_done) {
          out.completed = true;
          out.end_time_us = now;
          phase = Phase::done;
        }
        break;
      }
      case Phase::estopping:
        if ((fleet.allStopped() && now >= estop_deadline - 500'000) || now >= estop_deadline) {
          out.all_stopped = fleet.allStopped();
          out.end_time_us = now;
          phase = Phase::done;
        }
        break;
      case Phase::done:
        break;
    }
    if (phase != Phase::done) opt.idle();
  }

  for (const RobotMission& r : mission.robots) {
    const auto& s = fleet.robot(r.node);
    const TelemetryAccumulator& a = tel[r.node];
    RobotTelemetry t;
    t.node = r.node;
    t.phase = link::toString(s.phase);
    t.reports = a.reports;
    t.max_tracking_error = a.max_error;
    t.mean_tracking_error = a.running_reports ? a.sum_error / static_cast<double>(a.running_reports) : 0.0;
    t.max_solve_time_us = a.max_solve;
    t.fault_flags = a.flags;
    if (s.last_status) {
      t.last_state = proto::toString(s.last_status->state);
      t.last_stop_reason = proto::toString(s.last_status->stop_reason);
    }
    out.robots.push_back(t);
  }
  out.report = fleet.report();
  if (opt.object_feedback) opt.object_feedback->on_event = nullptr;
  fleet.on_event = nullptr;
  fleet.on_status = nullptr;
  return out;
}

EmulatedPoseSensor::EmulatedPoseSensor(const PoseSensorOptions& o) : options_(o), rng_(o.seed) {
  if (!(o.rate_hz > 0.0 && o.rate_hz <= 1000.0) || !(o.latency >= 0.0 && o.latency <= 1.0) ||
      !(o.position_noise >= 0.0 && o.position_noise <= 0.1) || !(o.angle_noise >= 0.0 && o.angle_noise <= 1.0))
    throw std::invalid_argument(
        "pose sensor: rate_hz must be in (0, 1000], latency in [0, 1] s, position_noise in [0, 0.1] m, "
        "angle_noise in [0, 1] rad");
  period_us_ = static_cast<std::uint64_t>(std::llround(1e6 / o.rate_hz));
  latency_us_ = static_cast<std::uint64_t>(std::llround(o.latency * 1e6));
}

void EmulatedPoseSensor::step(const Emulator& emulator, std::uint64_t start_us, ObjectFeedback& feedback) {
  if (start_us == 0) return;
  const std::uint64_t now_us = emulator.nowUs();
  const double t = (static_cast<double>(now_us) - static_cast<double>(start_us)) * 1e-6;
  if (now_us >= next_us_ && (options_.fails_at < 0.0 || t < options_.fails_at)) {
    Capture c{now_us + latency_us_, t, emulator.world().objectPose()};
    c.pose.x += options_.position_noise * unit_noise_(rng_);
    c.pose.y += options_.position_noise * unit_noise_(rng_);
    c.pose.theta += options_.angle_noise * unit_noise_(rng_);
    captures_.push_back(c);
    next_us_ = std::max(next_us_ + period_us_, now_us);
  }
  while (!captures_.empty() && captures_.front().deliver_us <= now_us) {
    feedback.observe(captures_.front().t, captures_.front().pose, options_.latency);
    captures_.pop_front();
  }
}

EmulatorDef emulatorForPlan(const planner::Plan& plan, const Mission& mission, const EmulatedMissionOptions& options) {
  EmulatorDef def = options.emulator;
  const planner::Object& object = plan.scenario.object;
  def.object = {objectOutline(object), object.mass, object.floor_friction,
                options.contact_friction.value_or(object.contact_friction)};
  const planner::Pose2 o0 = planner::objectPoseAt(plan.scenario.trajectory, plan.references, 0.0);
  def.object_start = {o0.x, o0.y, o0.theta};
  def.robots.clear();
  for (const RobotMission& r : mission.robots) {
    EmulatedRobotDef d;
    d.node = r.node;
    d.start = r.start;
    d.radius = plan.scenario.agents.radius;
    d.mass = options.robot_mass;
    d.stall_force = options.stall_force;
    d.free_ring = options.free_ring;
    def.robots.push_back(d);
  }
  return def;
}

EmulatedMissionResult runEmulatedMission(const planner::Plan& plan, const EmulatedMissionOptions& options) {
  const Mission mission = missionFromPlan(plan);
  const planner::References& refs = plan.references;
  const planner::Trajectory& trajectory = plan.scenario.trajectory;
  std::optional<ObjectFeedback> feedback;
  link::FleetConfig fleet_config = options.fleet;
  std::optional<EmulatedPoseSensor> sensor;
  if (options.object_feedback) {
    sensor.emplace(options.pose_sensor);
    feedback.emplace(plan, mission, *options.object_feedback);
    if (fleet_config.max_ahead_points == 0) fleet_config.max_ahead_points = requiredAheadPoints(mission);
  }
  Emulator emu(emulatorForPlan(plan, mission, options));
  emu.setRecording(options.record_trace);
  auto port = emu.connectHost("host");
  std::unique_ptr<link::TrafficLog> log;
  if (!options.log_path.empty()) log = std::make_unique<link::TrafficLog>(options.log_path);
  link::ChannelOptions channel;
  channel.log = log.get();
  link::Fleet fleet(*port, fleet_config, emu.clock(), channel);

  const std::size_t n = mission.robots.size();
  EmulatedMissionResult result;
  result.robots.resize(n);
  std::vector<Eigen::Vector2d> last_position(n), last_relative(n);
  std::vector<std::size_t> in_contact(n, 0), tracking_samples(n, 0);
  std::vector<double> tracking_sq(n, 0.0);
  std::size_t push_steps = 0;
  double relative_motion = 0.0, deviation_sum = 0.0;
  const auto inObjectFrame = [](const Pose2& o, const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - Eigen::Vector2d(o.x, o.y);
    const double c = std::cos(o.theta), s = std::sin(o.theta);
    return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  // The reference as streamed (with object feedback: corrected), interpolated at time t.
  const auto referenceAt = [&](std::size_t i, double t) {
    const auto& points = fleet.robot(mission.robots[i].node).reference;
    const auto at = [&](std::size_t k) { return Eigen::Vector2d(q16(points[k].x_m_q16), q16(points[k].y_m_q16)); };
    const double u = std::max(0.0, t / refs.dt);
    const auto k = static_cast<std::size_t>(std::floor(u));
    if (k + 1 >= points.size()) return at(points.size() - 1);
    const double a = u - static_cast<double>(k);
    return Eigen::Vector2d((1.0 - a) * at(k) + a * at(k + 1));
  };
  for (std::size_t i = 0; i < n; ++i) {
    last_position[i] = emu.world().agentPosition(i);
    last_relative[i] = inObjectFrame(emu.world().objectPose(), last_position[i]);
  }
  bool silenced = false;

  SuperviseOptions sup;
  sup.idle = [&] {
    const std::uint64_t start = fleet.startTimeUs();
    if (options.silent_robot && !silenced && start != 0 &&
        static_cast<double>(emu.nowUs()) >= static_cast<double>(start) + options.silence_at * 1e6) {
      emu.setTransmitting(*options.silent_robot, false);
      silenced = true;
    }
    emu.step();
    ++result.steps;
    const World& w = emu.world();
    const double t = start == 0 ? -1.0 : (static_cast<double>(emu.nowUs()) - static_cast<double>(start)) * 1e-6;
    const Pose2 pose = w.objectPose();
    if (sensor) sensor->step(emu, start, *feedback);
    const planner::Pose2 r = planner::objectPoseAt(trajectory, refs, std::max(0.0, t));
    const Pose2 ref{r.x, r.y, r.theta};
    const bool pushing = t > refs.push_start + 1e-9 && t <= refs.push_end + 1e-9;
    if (pushing) {
      ++push_steps;
      const double dev = std::hypot(pose.x - ref.x, pose.y - ref.y);
      result.max_deviation = std::max(result.max_deviation, dev);
      deviation_sum += dev;
      result.final_error = dev;
      result.final_angle_error = std::abs(wrapped(pose.theta - ref.theta));
    }
    std::vector<Eigen::Vector2d> robot_ref(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d p = w.agentPosition(i);
      const Eigen::Vector2d q = inObjectFrame(pose, p);
      robot_ref[i] = referenceAt(i, std::max(0.0, t));
      RobotOutcome& out = result.robots[i];
      const bool running = emu.core(i).controller().supervisor().state() == core::RunState::running;
      if (running && t >= 0.0 && t <= refs.push_end + 1e-9) {
        const double e = (p - robot_ref[i]).norm();
        out.max_tracking_error = std::max(out.max_tracking_error, e);
        tracking_sq[i] += e * e;
        ++tracking_samples[i];
        out.final_pose_error = e;
      }
      if (pushing) {
        const Eigen::Vector2d f = w.contactForce(i);
        const double gap = w.contactGap(i);
        const Eigen::Vector2d dx = p - last_position[i];
        out.work += f.dot(dx);
        out.path_length += dx.norm();
        out.max_gap = std::max(out.max_gap, gap);
        relative_motion += (q - last_relative[i]).norm();
        if (gap <= options.contact_tolerance) {
          ++in_contact[i];
        } else {
          out.kept_contact = false;
        }
      }
      last_position[i] = p;
      last_relative[i] = q;
    }
    if (options.record_trace) {
      result.trace_time.push_back(t);
      result.object_reference.push_back(ref);
      result.robot_reference.push_back(std::move(robot_ref));
      if (feedback)
        result.trace_correction.push_back(
            feedback->correctionAt(static_cast<std::size_t>(std::max(0.0, std::round(t / refs.dt)))));
    }
  };

  if (feedback) sup.object_feedback = &*feedback;
  result.mission = superviseMission(fleet, mission, sup);
  if (feedback) result.feedback = feedback->summary();
  result.simulated_time = static_cast<double>(result.steps) * emu.world().timeStep();
  result.delta = relative_motion / trajectory.pathLength();
  result.mean_deviation = push_steps ? deviation_sum / static_cast<double>(push_steps) : 0.0;
  result.success = result.mission.completed && push_steps > 0;
  for (std::size_t i = 0; i < n; ++i) {
    RobotOutcome& out = result.robots[i];
    out.node = mission.robots[i].node;
    out.mean_force = out.path_length > 0.0 ? out.work / out.path_length : 0.0;
    out.contact_fraction = push_steps ? static_cast<double>(in_contact[i]) / static_cast<double>(push_steps) : 0.0;
    out.rms_tracking_error = tracking_samples[i] ? std::sqrt(tracking_sq[i] / static_cast<double>(tracking_samples[i])) : 0.0;
    out.skipped_steps = emu.skippedSteps(i);
    out.telemetry = result.mission.robots[i];
    result.E += out.mean_force;
    result.success = result.success && out.kept_contact;
  }
  result.bus = emu.bus().counters();
  result.channel = fleet.channel().counters();
  if (log) {
    log->flush();
    result.frames_logged = log->lines();
  }
  if (options.record_trace) result.trace = emu.trace();
  return result;
}

}  // namespace pushgrasp::sim
