#include "pushgrasp/sim/object_feedback.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pushgrasp/sim/emulated_mission.hpp"

namespace pushgrasp::sim {
namespace {

std::string num(double v, int precision = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v;
  return s.str();
}

void requireRange(double value, double lo, double hi, const char* field) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream s;
    s << "object feedback: " << field << " = " << value << " is outside [" << lo << ", " << hi << "]";
    throw std::invalid_argument(s.str());
  }
}

// Scales (x, y) down to length at most `limit`.
void clampNorm(double& x, double& y, double limit) {
  const double n = std::hypot(x, y);
  if (n > limit && n > 0.0) {
    x *= limit / n;
    y *= limit / n;
  }
}

}  // namespace

void ObjectFeedbackOptions::validate() const {
  requireRange(position_gain, 0.0, 10.0, "position_gain");
  requireRange(position_integral, 0.0, 10.0, "position_integral");
  requireRange(angle_gain, 0.0, 10.0, "angle_gain");
  requireRange(angle_integral, 0.0, 10.0, "angle_integral");
  requireRange(max_offset, 0.0, 0.5, "max_offset");
  requireRange(max_angle, 0.0, 1.5, "max_angle");
  requireRange(max_rate, 1e-4, 0.5, "max_rate");
  requireRange(max_angle_rate, 1e-4, 5.0, "max_angle_rate");
  requireRange(max_accel, 1e-4, 5.0, "max_accel");
  requireRange(max_angle_accel, 1e-4, 50.0, "max_angle_accel");
  requireRange(gate, 1e-3, 10.0, "gate");
  requireRange(gate_angle, 1e-3, 3.2, "gate_angle");
  requireRange(timeout, 0.01, 60.0, "timeout");
  requireRange(saturation_error, 1e-4, 1.0, "saturation_error");
}

std::uint16_t requiredAheadPoints(const Mission& mission) {
  if (mission.robots.empty()) throw std::invalid_argument("object feedback: the mission has no robots");
  std::uint32_t most = 0;
  for (const RobotMission& r : mission.robots) {
    const proto::Parameters& p = r.parameters;
    const std::uint32_t period = std::max<std::uint32_t>(1U, p.reference_period_us);
    // The horizon plus 320 ms of slack (chunk, acknowledgement and retransmission latency).
    const std::uint32_t horizon_us = static_cast<std::uint32_t>(p.horizon) * p.controller_period_us + 320'000U;
    most = std::max(most, (horizon_us + period - 1U) / period);
  }
  return static_cast<std::uint16_t>(std::min<std::uint32_t>(most, 65535U));
}

ObjectFeedback::ObjectFeedback(const planner::Plan& plan, const Mission& mission, ObjectFeedbackOptions options)
    : plan_(plan), options_(options) {
  options_.validate();
  const planner::References& refs = plan.references;
  if (refs.agents.empty()) throw std::invalid_argument("object feedback: the plan has no references");
  if (mission.robots.size() != refs.agents.size())
    throw std::invalid_argument("object feedback: the mission has " + std::to_string(mission.robots.size()) +
                                " robots, the plan " + std::to_string(refs.agents.size()));
  for (std::size_t i = 0; i < refs.agents.size(); ++i) {
    if (mission.robots[i].reference.size() != refs.agents[i].samples.size())
      throw std::invalid_argument("object feedback: robot " + std::to_string(i) +
                                  "'s reference does not have the plan's length");
    nodes_.push_back(mission.robots[i].node);
    offsets_.push_back(planner::agentOffset(plan.scenario.trajectory, refs.agents[i]));
    points_ = std::max(points_, refs.agents[i].samples.size());
  }
  // Worst case on the wire: the fastest planned push speed plus the correction's own speed.
  double fastest = 0.0, farthest = 0.0;
  for (std::size_t i = 0; i < refs.agents.size(); ++i) {
    for (const planner::ReferenceSample& sample : refs.agents[i].samples) fastest = std::max(fastest, sample.v);
    farthest = std::max(farthest, std::hypot(offsets_[i].x, offsets_[i].y));
  }
  const double worst = fastest + std::sqrt(2.0) * options_.max_rate + options_.max_angle_rate * farthest;
  if (worst >= 0.95)
    throw std::invalid_argument("object feedback: planned speed " + num(fastest) + " m/s + max_rate + max_angle_rate × " +
                                num(farthest) + " m = " + num(worst) +
                                " m/s leaves the wire's 1 m/s; lower max_rate / max_angle_rate");
  push_first_ = static_cast<std::size_t>(std::ceil(refs.push_start / refs.dt - 1e-9));
  schedule_.assign(points_, Delta{});
  // The object's nominal motion at every push index (the same for every robot), once.
  const std::vector<planner::ReferenceSample>& longest = std::max_element(
      refs.agents.begin(), refs.agents.end(), [](const auto& a, const auto& b) { return a.samples.size() < b.samples.size(); })->samples;
  for (std::size_t k = push_first_; k < points_; ++k)
    instants_.push_back(planner::pushInstant(plan.scenario.trajectory, refs,
                                             std::clamp(longest[k].t, refs.push_start, refs.push_end)));
}

void ObjectFeedback::event(double t, const std::string& what) {
  if (on_event) on_event(t, what);
}

void ObjectFeedback::observe(double t, const Pose2& pose, double age) {
  ++summary_.poses;
  const planner::References& refs = plan_.references;
  if (!(t > refs.push_start) || t > refs.push_end) {
    ++summary_.outside_push;
    return;
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta) || (have_pose_ && t < last_t_)) {
    ++summary_.rejected;
    return;
  }
  if (!(age <= options_.timeout)) {
    ++summary_.rejected;
    if (!rejecting_) event(t, "object pose rejected: " + num(age) + " s old (stale beyond " + num(options_.timeout) + " s)");
    rejecting_ = true;
    return;
  }
  const planner::Pose2 ref = planner::objectPoseAt(plan_.scenario.trajectory, refs, t);
  const double ex = ref.x - pose.x, ey = ref.y - pose.y;
  const double etheta = planner::wrapAngle(ref.theta - pose.theta);
  const double e = std::hypot(ex, ey);
  if (e > options_.gate || std::abs(etheta) > options_.gate_angle) {
    ++summary_.rejected;
    if (!rejecting_)
      event(t, "object pose rejected: " + num(e) + " m / " + num(etheta) + " rad from its reference (gate " +
                   num(options_.gate) + " m / " + num(options_.gate_angle) + " rad)");
    rejecting_ = true;
    return;
  }
  rejecting_ = false;
  const double dt = have_pose_ ? std::clamp(t - last_t_, 0.0, options_.timeout) : 0.0;
  if (!saturated_) {
    ix_ += ex * dt;
    iy_ += ey * dt;
    itheta_ += etheta * dt;
  }
  if (options_.position_integral > 0.0) clampNorm(ix_, iy_, options_.max_offset / options_.position_integral);
  if (options_.angle_integral > 0.0) {
    const double limit = options_.max_angle / options_.angle_integral;
    itheta_ = std::clamp(itheta_, -limit, limit);
  }
  ex_ = ex;
  ey_ = ey;
  etheta_ = etheta;
  if (lost_) {
    lost_ = false;
    event(t, "object feedback resumed");
  }
  have_pose_ = true;
  last_t_ = t;
  dirty_ = true;
  ++summary_.used;
  summary_.max_error = std::max(summary_.max_error, e);
}

ObjectFeedback::Delta ObjectFeedback::target() const {
  Delta d;
  d.dx = options_.position_gain * ex_ + options_.position_integral * ix_;
  d.dy = options_.position_gain * ey_ + options_.position_integral * iy_;
  clampNorm(d.dx, d.dy, options_.max_offset);
  d.dtheta = std::clamp(options_.angle_gain * etheta_ + options_.angle_integral * itheta_, -options_.max_angle,
                        options_.max_angle);
  return d;
}

planner::PoseCorrection ObjectFeedback::correctionAt(std::size_t k) const {
  planner::PoseCorrection c;
  if (computed_end_ == 0) return c;
  // Beyond what was computed the schedule holds its last value.
  const std::size_t last = computed_end_ - 1;
  k = std::min(k, last);
  const Delta& d = schedule_[k];
  c.dx = d.dx;
  c.dy = d.dy;
  c.dtheta = d.dtheta;
  // Central difference (the rate at the point; a backward one lags it by half a period and
  // measurably worsens the push). The first unsent point's rate looks at the point after it,
  // which a later rebuild may move by at most 2 · max_accel · dt² — the only way robots whose
  // streams lag each other can differ: in that point's speed, by ≤ 2 · max_accel · dt.
  const std::size_t a = k > 0 ? k - 1 : k;
  const std::size_t b = std::min(k + 1, last);
  if (b > a) {
    const double span = static_cast<double>(b - a) * plan_.references.dt;
    c.dx_rate = (schedule_[b].dx - schedule_[a].dx) / span;
    c.dy_rate = (schedule_[b].dy - schedule_[a].dy) / span;
    c.dtheta_rate = (schedule_[b].dtheta - schedule_[a].dtheta) / span;
  }
  return c;
}

void ObjectFeedback::apply(link::Fleet& fleet, double t) {
  const std::uint16_t ahead = fleet.config().max_ahead_points;
  if (ahead == 0)
    throw std::logic_error("object feedback: FleetConfig::max_ahead_points is 0 (the whole reference may be sent "
                           "at once); set it, e.g. to requiredAheadPoints()");
  const planner::References& refs = plan_.references;
  if (t > refs.push_start + options_.timeout && t <= refs.push_end && !lost_) {
    const double last = have_pose_ ? last_t_ : refs.push_start;
    if (t - last > options_.timeout) {
      lost_ = true;
      ++summary_.losses;
      event(t, "object feedback lost: no pose for " + num(t - last) + " s, holding the correction");
    }
  }
  // Anti-windup from the robots' own reports: is any running robot behind its reference?
  std::string lagging;
  for (const std::uint8_t node : nodes_) {
    const auto& st = fleet.robot(node).last_status;
    if (!lagging.empty() || !st || st->state != proto::RobotState::running) continue;
    const double error = static_cast<double>(st->tracking_error_m_q16) / 65536.0;
    if (error > options_.saturation_error)
      lagging = "robot " + std::to_string(node) + " lags its reference by " + num(error) + " m";
  }
  if (!lagging.empty() && !saturated_) {
    ++summary_.saturations;
    event(t, lagging + ": holding the correction (anti-windup)");
  }
  saturated_ = !lagging.empty();
  std::size_t committed = committed_;
  for (const std::uint8_t node : nodes_) committed = std::max<std::size_t>(committed, fleet.firstUnsentIndex(node));
  committed_ = std::min(committed, points_);
  // Statistics over the points that some robot holds (final: never rewritten).
  for (; stats_upto_ < committed_; ++stats_upto_) {
    const Delta& d = schedule_[stats_upto_];
    summary_.max_offset = std::max(summary_.max_offset, std::hypot(d.dx, d.dy));
    summary_.max_angle = std::max(summary_.max_angle, std::abs(d.dtheta));
  }
  const std::size_t window = static_cast<std::size_t>(ahead) + 32U;
  if (!dirty_ && (committed_ + ahead <= computed_end_ || computed_end_ == points_)) return;

  // The schedule from the first index no robot holds: towards the target with bounded rate
  // and acceleration, braking before it.
  const std::size_t begin = std::max(committed_, push_first_);
  const std::size_t end = std::min(points_, begin + window);
  const Delta goal = target();
  const double dt = refs.dt;
  const auto axis = [dt](double prev2, double prev, double goal_value, double vmax, double amax) {
    const double v_prev = (prev - prev2) / dt;
    const double remaining = goal_value - prev;
    const double v_want = std::copysign(std::min(vmax, std::sqrt(2.0 * amax * std::abs(remaining))), remaining);
    const double v_reach = remaining / dt;  // do not step past the goal
    double v = std::clamp(v_want, v_prev - amax * dt, v_prev + amax * dt);
    v = remaining >= 0.0 ? std::min(v, v_reach) : std::max(v, v_reach);
    return prev + std::clamp(v, -vmax, vmax) * dt;
  };
  // Per axis in x and y: |Δ rate| ≤ √2 · max_rate overall, documented as a per-axis bound.
  for (std::size_t k = begin; k < end; ++k) {
    const Delta p1 = k >= 1 ? schedule_[k - 1] : Delta{};
    const Delta p2 = k >= 2 ? schedule_[k - 2] : Delta{};
    schedule_[k] = {axis(p2.dx, p1.dx, goal.dx, options_.max_rate, options_.max_accel),
                    axis(p2.dy, p1.dy, goal.dy, options_.max_rate, options_.max_accel),
                    axis(p2.dtheta, p1.dtheta, goal.dtheta, options_.max_angle_rate, options_.max_angle_accel)};
  }
  computed_end_ = std::max(computed_end_, end);
  dirty_ = false;

  // Every robot's new points first, then the updates: no robot gets a partial correction.
  struct Update {
    std::size_t robot;
    std::size_t from;
    std::vector<proto::ReferencePoint> points;
  };
  std::vector<Update> updates;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const planner::AgentReference& agent = refs.agents[i];
    const std::size_t from = std::max<std::size_t>(fleet.firstUnsentIndex(nodes_[i]), push_first_);
    const std::size_t to = std::min(end, agent.samples.size());
    if (from >= to) continue;
    std::vector<proto::ReferencePoint> points;
    points.reserve(to - from);
    const std::string where = "object feedback, robot " + std::to_string(nodes_[i]);
    for (std::size_t k = from; k < to; ++k) {
      const planner::PoseCorrection c = correctionAt(k);
      const planner::ReferenceSample s =
          planner::correctedPushSample(instants_[k - push_first_], refs, agent, offsets_[i], c, agent.samples[k].theta);
      points.push_back(toWirePoint(s, where));
    }
    updates.push_back({i, from, std::move(points)});
  }
  for (const Update& u : updates)
    if (fleet.updateReference(nodes_[u.robot], static_cast<std::uint32_t>(u.from), u.points))
      summary_.points_rewritten += u.points.size();
}

}  // namespace pushgrasp::sim
