// The whole core behind a host-side HAL: a kinematic differential-drive robot (exact arcs
// from the commanded step rates), its step counters, and a serial or CAN link that a host
// peer drives with the protocol's own encoders. Black-box: only bytes/frames in and out.
#include <catch2/catch.hpp>

#include <cmath>
#include <deque>
#include <random>
#include <vector>

#include "pushgrasp/core/core.hpp"
#include "pushgrasp/proto/proto.hpp"
#include "reference_mpc.hpp"

using namespace pushgrasp;

namespace {

constexpr double kStep = M_PI * 0.041 / 1000.0;
constexpr double kAxle = 0.053;

class KinematicHal final : public hal::Hal {
 public:
  explicit KinematicHal(hal::LinkKind kind) : kind_(kind) {}

  std::uint64_t nowUs() override { return now_us; }
  void setWheelSpeeds(std::int32_t l, std::int32_t r) override {
    left_sps = l;
    right_sps = r;
    ++commands;
  }
  hal::StepCounts readStepCounts() override {
    return {static_cast<std::int32_t>(std::floor(steps_l)), static_cast<std::int32_t>(std::floor(steps_r))};
  }
  hal::LinkKind linkKind() const override { return kind_; }
  std::size_t readLink(std::span<std::uint8_t> out) override {
    std::size_t n = 0;
    while (n < out.size() && !rx.empty()) {
      out[n++] = rx.front();
      rx.pop_front();
    }
    return n;
  }
  bool writeLink(std::span<const std::uint8_t> bytes) override {
    tx.insert(tx.end(), bytes.begin(), bytes.end());
    return true;
  }
  bool receiveCan(hal::CanFrame& out) override {
    if (rx_frames.empty()) {
      return false;
    }
    out = rx_frames.front();
    rx_frames.pop_front();
    return true;
  }
  bool sendCan(const hal::CanFrame& frame) override {
    tx_frames.push_back(frame);
    return true;
  }
  void setFaultLed(bool on) override { fault_led = on; }

  /// Moves the robot for dt at the commanded wheel speeds (exact arc).
  void advance(std::uint64_t dt_us) {
    const double dt = static_cast<double>(dt_us) * 1e-6;
    const double vl = left_sps * kStep;
    const double vr = right_sps * kStep;
    test::integrateUnicycle(x, y, theta, (vl + vr) / 2, (vr - vl) / kAxle, dt);
    steps_l += left_sps * dt;
    steps_r += right_sps * dt;
    now_us += dt_us;
  }

  std::uint64_t now_us = 1'000'000;
  std::int32_t left_sps = 0, right_sps = 0;
  int commands = 0;
  double steps_l = 0, steps_r = 0;
  double x = 0, y = 0, theta = 0;
  bool fault_led = false;
  std::deque<std::uint8_t> rx;
  std::vector<std::uint8_t> tx;
  std::deque<hal::CanFrame> rx_frames;
  std::vector<hal::CanFrame> tx_frames;

 private:
  hal::LinkKind kind_;
};

/// Host side over serial: encodes to the robot, decodes what it sent back.
class SerialHost {
 public:
  explicit SerialHost(KinematicHal& hal, std::uint8_t node = 1) : hal_(hal), node_(node) {}
  void send(const proto::Message& m) {
    std::uint8_t wire[proto::kMaxSerialWireBytes];
    const proto::EncodeResult r = proto::encodeSerialFrame(seq_++, node_, m, wire);
    REQUIRE(r.status == proto::Status::ok);
    hal_.rx.insert(hal_.rx.end(), wire, wire + r.size);
  }
  /// Decodes everything the robot sent since the last call.
  std::vector<proto::Message> receive() {
    std::vector<proto::Message> out;
    for (const std::uint8_t b : hal_.tx) {
      proto::SerialFrame f{};
      if (decoder_.push(b, f) == proto::Status::ok) {
        out.push_back(f.message);
      }
    }
    hal_.tx.clear();
    return out;
  }

 private:
  KinematicHal& hal_;
  std::uint8_t node_;
  std::uint8_t seq_ = 0;
  proto::SerialDecoder decoder_;
};

template <typename T>
std::vector<T> only(const std::vector<proto::Message>& ms) {
  std::vector<T> out;
  for (const auto& m : ms) {
    if (const auto* p = std::get_if<T>(&m)) {
      out.push_back(*p);
    }
  }
  return out;
}

proto::Parameters defaultParameters(std::uint8_t revision = 1) {
  proto::Parameters p;
  p.revision = revision;
  p.r_wheel_q16 = 1U << 12;  // 1/16, the core's default weight
  return p;
}

/// A reference starting at the origin heading +x: straight, then a left arc.
std::vector<proto::ReferencePoint> reference(int points, double period) {
  std::vector<proto::ReferencePoint> out;
  double x = 0, y = 0, th = 0;
  for (int k = 0; k < points; ++k) {
    const double t = k * period;
    const double v = 0.08;
    const double w = t < 1.0 ? 0.0 : 0.6;
    proto::ReferencePoint p;
    p.x_m_q16 = static_cast<std::int32_t>(std::lround(x * 65536));
    p.y_m_q16 = static_cast<std::int32_t>(std::lround(y * 65536));
    p.theta_rad_q13 = static_cast<std::int16_t>(std::lround(std::remainder(th, 2 * M_PI) * 8192));
    p.v_m_per_s_q15 = static_cast<std::int16_t>(std::lround(v * 32768));
    p.omega_rad_per_s_q12 = static_cast<std::int16_t>(std::lround(w * 4096));
    out.push_back(p);
    test::integrateUnicycle(x, y, th, v, t + period <= 1.0 ? 0.0 : 0.6, period);
  }
  return out;
}

proto::ReferenceChunk chunkOf(const std::vector<proto::ReferencePoint>& pts, std::size_t first) {
  proto::ReferenceChunk c;
  c.first_index = static_cast<std::uint16_t>(first);
  c.count = static_cast<std::uint8_t>(std::min<std::size_t>(proto::kMaxChunkPoints, pts.size() - first));
  for (std::size_t i = 0; i < c.count; ++i) {
    c.points[i] = pts[first + i];
  }
  return c;
}

template <typename CoreT>
void runFor(CoreT& core, KinematicHal& hal, std::uint64_t us, std::uint64_t step_us = 1000) {
  for (std::uint64_t t = 0; t < us; t += step_us) {
    core.poll();
    hal.advance(step_us);
  }
}

void handshake(SerialHost& host, core::CoreBase& core, KinematicHal& hal) {
  host.send(proto::Ping{proto::kProtocolVersion, 77});
  core.poll();
  const auto pongs = only<proto::Pong>(host.receive());
  REQUIRE(pongs.size() == 1);
  REQUIRE(pongs[0].nonce == 77);
  (void)hal;
}

}  // namespace

TEST_CASE("a streamed reference is executed and the robot ends on it", "[core]") {
  KinematicHal hal(hal::LinkKind::serial);
  core::Core<64, 32> core(hal, core::CoreConfig{});
  SerialHost host(hal);
  handshake(host, core, hal);
  host.send(defaultParameters());
  core.poll();
  auto acks = only<proto::Ack>(host.receive());
  REQUIRE(acks.size() == 1);
  REQUIRE(acks[0].result == proto::AckResult::accepted);
  REQUIRE(acks[0].buffer_free_points == 64);

  const auto pts = reference(200, 0.02);  // 4 s, longer than the 64-point buffer
  std::size_t next = 0;
  std::size_t free_points = 64;
  const auto stream = [&] {
    while (next < pts.size() && free_points >= proto::kMaxChunkPoints) {
      host.send(chunkOf(pts, next));
      core.poll();
      for (const auto& a : only<proto::Ack>(host.receive())) {
        REQUIRE(a.acked_type == proto::MessageType::reference_chunk);
        REQUIRE(a.result == proto::AckResult::accepted);
        next = a.next_expected_index;
        free_points = a.buffer_free_points;
      }
    }
  };
  stream();
  REQUIRE(next == 64);
  host.send(proto::TimeBeacon{5'000'000});  // bus time 5 s at local 1 s (+ polls)
  core.poll();
  const std::uint64_t local_now = hal.now_us;
  host.send(proto::Start{5'000'000 + 100'000, 1});
  core.poll();
  REQUIRE(only<proto::Ack>(host.receive()).at(0).result == proto::AckResult::accepted);
  REQUIRE(core.controller().supervisor().state() == core::RunState::armed);
  REQUIRE(core.controller().supervisor().startTimeUs() == local_now + 100'000);

  bool stop_sent = false;
  double max_err = 0;
  for (int ms = 0; ms < 5000; ++ms) {
    if (ms % 100 == 0) {
      host.send(proto::TimeBeacon{5'000'000 + (hal.now_us - local_now)});
    }
    core.poll();
    const auto received = host.receive();
    for (const auto& a : only<proto::Ack>(received)) {
      if (a.acked_type == proto::MessageType::reference_chunk) {
        next = a.next_expected_index;
      }
      free_points = a.buffer_free_points;
    }
    for (const auto& s : only<proto::StatusReport>(received)) {  // flow control from telemetry
      free_points = 64U - s.buffer_fill_points;
    }
    stream();
    if (next == pts.size() && !stop_sent) {
      host.send(proto::Stop{1, proto::StopMode::end_of_run});
      stop_sent = true;
    }
    const auto st = core.controller().status();
    if (st.state == core::RunState::running && st.executing_index > 10) {
      max_err = std::max(max_err, core::Real::fromRaw(st.tracking_error.raw()).raw() / 1048576.0);
    }
    hal.advance(1000);
  }
  const auto& sup = core.controller().supervisor();
  INFO("reason " << core::toString(sup.reason()) << ", flags " << sup.faultFlags());
  REQUIRE(sup.state() == core::RunState::idle);
  REQUIRE(sup.reason() == core::StopReason::end_of_reference);
  REQUIRE(hal.left_sps == 0);
  REQUIRE(hal.right_sps == 0);
  // The robot (true kinematics, not odometry) ends within 1 cm of the reference's end.
  const auto& end = pts.back();
  REQUIRE(std::hypot(hal.x - end.x_m_q16 / 65536.0, hal.y - end.y_m_q16 / 65536.0) < 0.01);
  REQUIRE(max_err < 0.01);
  // Odometry agrees with the true pose (only step quantisation separates them).
  const auto pose = core.controller().odometry().pose();
  REQUIRE(std::abs(pose.x.raw() / 1048576.0 - hal.x) < 1e-3);
  REQUIRE(std::abs(pose.y.raw() / 1048576.0 - hal.y) < 1e-3);
}

TEST_CASE("link watchdog: the robot brakes to a stop and reports why", "[core]") {
  KinematicHal hal(hal::LinkKind::serial);
  core::Core<> core(hal, core::CoreConfig{});
  SerialHost host(hal);
  handshake(host, core, hal);
  host.send(defaultParameters());
  const auto pts = reference(100, 0.02);
  for (std::size_t i = 0; i < pts.size(); i += proto::kMaxChunkPoints) {
    host.send(chunkOf(pts, i));
  }
  host.send(proto::Start{hal.now_us, 1});  // no beacon: bus time = local time
  core.poll();
  runFor(core, hal, 150'000);
  REQUIRE(core.controller().supervisor().state() == core::RunState::running);
  REQUIRE(hal.left_sps != 0);
  host.receive();
  runFor(core, hal, 400'000);  // silence > 200 ms
  REQUIRE(core.controller().supervisor().state() == core::RunState::fault);
  REQUIRE(core.controller().supervisor().reason() == core::StopReason::watchdog);
  REQUIRE(hal.left_sps == 0);
  REQUIRE(hal.fault_led);
  const auto statuses = only<proto::StatusReport>(host.receive());
  REQUIRE_FALSE(statuses.empty());
  bool saw_stopping = false;
  for (const auto& s : statuses) {
    saw_stopping = saw_stopping || s.state == proto::RobotState::stopping;
  }
  REQUIRE(saw_stopping);
  REQUIRE(statuses.back().state == proto::RobotState::fault);
  REQUIRE(statuses.back().stop_reason == proto::StopReason::watchdog);
  REQUIRE((statuses.back().fault_flags & proto::fault::watchdog) != 0);
  // New parameters (a new revision) clear the fault.
  host.send(defaultParameters(2));
  core.poll();
  REQUIRE(core.controller().supervisor().state() == core::RunState::idle);
}

TEST_CASE("e-stop stops the wheels on reception", "[core]") {
  KinematicHal hal(hal::LinkKind::serial);
  core::Core<> core(hal, core::CoreConfig{});
  SerialHost host(hal);
  handshake(host, core, hal);
  host.send(defaultParameters());
  const auto pts = reference(100, 0.02);
  for (std::size_t i = 0; i < pts.size(); i += proto::kMaxChunkPoints) {
    host.send(chunkOf(pts, i));
  }
  host.send(proto::Start{hal.now_us, 1});
  runFor(core, hal, 100'000);
  REQUIRE(hal.left_sps != 0);
  host.send(proto::EmergencyStop{9});
  core.poll();  // no time passes: the same poll acts
  REQUIRE(hal.left_sps == 0);
  REQUIRE(hal.right_sps == 0);
  REQUIRE(core.controller().supervisor().state() == core::RunState::fault);
  REQUIRE(core.controller().supervisor().reason() == core::StopReason::emergency_stop);
  const auto acks = only<proto::Ack>(host.receive());
  REQUIRE(acks.back().acked_type == proto::MessageType::emergency_stop);
}

TEST_CASE("gaps are reported, bad parameters rejected, garbage survived", "[core]") {
  KinematicHal hal(hal::LinkKind::serial);
  core::Core<> core(hal, core::CoreConfig{});
  SerialHost host(hal);
  // Random bytes before anything: the decoder resynchronises.
  std::mt19937 rng(1);
  for (int i = 0; i < 4000; ++i) {
    hal.rx.push_back(static_cast<std::uint8_t>(rng()));
  }
  hal.rx.push_back(0);
  core.poll();
  for (int i = 0; i < 20; ++i) {
    core.poll();
  }
  host.receive();
  handshake(host, core, hal);

  auto bad = defaultParameters(1);
  bad.horizon = 40;  // above the core's capacity of 32
  host.send(bad);
  core.poll();
  REQUIRE(only<proto::Ack>(host.receive()).at(0).result == proto::AckResult::rejected);
  REQUIRE(core.link().rejectedParameters() == 1);
  host.send(proto::Start{hal.now_us, 1});
  core.poll();
  REQUIRE(only<proto::Ack>(host.receive()).at(0).result == proto::AckResult::rejected);

  host.send(defaultParameters(2));
  const auto pts = reference(40, 0.02);
  host.send(chunkOf(pts, 8));  // ahead of index 0
  core.poll();
  const auto out = host.receive();
  const auto gaps = only<proto::GapRequest>(out);
  REQUIRE(gaps.size() == 1);
  REQUIRE(gaps[0].from_index == 0);
  REQUIRE(gaps[0].count == 8);
  REQUIRE(core.controller().buffer().size() == 0);
}

TEST_CASE("two cores share a CAN bus in one process without interfering", "[core]") {
  KinematicHal hal1(hal::LinkKind::can_classic);
  KinematicHal hal2(hal::LinkKind::can_classic);
  core::CoreConfig c1;
  c1.link.node_id = 1;
  core::CoreConfig c2;
  c2.link.node_id = 2;
  core::Core<> core1(hal1, c1);
  core::Core<> core2(hal2, c2);
  proto::TransferIdCounter tids[3];
  const auto send = [&](const proto::Message& m, std::uint8_t node) {
    proto::CanFrame frames[proto::kMaxCanFramesPerTransfer];
    const auto r = proto::encodeCanMessage(m, node, tids[node].next(proto::messageType(m)), proto::CanMode::classic, frames);
    REQUIRE(r.status == proto::Status::ok);
    for (std::size_t i = 0; i < r.frames; ++i) {  // the bus: every node sees every frame
      hal1.rx_frames.push_back(frames[i]);
      hal2.rx_frames.push_back(frames[i]);
    }
  };
  for (std::uint8_t node = 1; node <= 2; ++node) {
    send(proto::Ping{proto::kProtocolVersion, node}, node);
    send(defaultParameters(), node);
  }
  const auto pts = reference(60, 0.02);
  for (std::size_t i = 0; i < pts.size(); i += proto::kMaxChunkPoints) {
    send(chunkOf(pts, i), 1);  // only robot 1 gets a reference
  }
  for (int i = 0; i < 40; ++i) {
    core1.poll();
    core2.poll();
  }
  REQUIRE(core1.controller().buffer().size() == 60);
  REQUIRE(core2.controller().buffer().size() == 0);
  send(proto::Start{hal1.now_us, 1}, proto::kBroadcastNode);  // broadcast start
  for (int ms = 0; ms < 300; ++ms) {
    if (ms % 100 == 0) {
      send(proto::TimeBeacon{hal1.now_us}, proto::kBroadcastNode);
    }
    core1.poll();
    core2.poll();
    hal1.advance(1000);
    hal2.advance(1000);
  }
  REQUIRE(core1.controller().supervisor().state() == core::RunState::running);
  REQUIRE(core2.controller().supervisor().state() == core::RunState::idle);  // no reference: start rejected
  REQUIRE(hal1.x > 0.015);
  REQUIRE(hal2.x == 0.0);
  // Robot 1 answered over CAN: a host-side reassembler decodes its acks and status.
  proto::StaticCanReassembler<8> host_rx(proto::CanRxFilter{false, 0});
  int statuses = 0;
  for (const auto& f : hal1.tx_frames) {
    proto::CanTransfer t;
    if (host_rx.accept(f, 0, t) == proto::Status::ok) {
      proto::Message m;
      REQUIRE(proto::decodeCanTransfer(t, m) == proto::Status::ok);
      statuses += std::holds_alternative<proto::StatusReport>(m) ? 1 : 0;
    }
  }
  REQUIRE(statuses >= 2);
}

TEST_CASE("wire formats convert to the core's exactly; parameters map field by field", "[core]") {
  proto::ReferencePoint w;
  w.x_m_q16 = -(1 << 23);  // -128 m, the wire's int24 limit
  w.y_m_q16 = 12345;
  w.theta_rad_q13 = -25736;  // about -pi
  w.v_m_per_s_q15 = 32767;
  w.omega_rad_per_s_q12 = -32768;
  const core::ReferencePoint p = core::toReferencePoint(w);
  REQUIRE(p.x.raw() == w.x_m_q16 * 16);
  REQUIRE(p.y.raw() == w.y_m_q16 * 16);
  REQUIRE(p.theta.raw() == w.theta_rad_q13 * 128);
  REQUIRE(p.v.raw() == w.v_m_per_s_q15 * 32);
  REQUIRE(p.omega.raw() == w.omega_rad_per_s_q12 * 256);

  proto::Parameters in = defaultParameters();
  in.wheel_radius_um = 21000;
  in.horizon = 12;
  in.controller_period_us = 40000;
  core::ControllerParams out;
  REQUIRE(core::toControllerParams(in, out));
  REQUIRE(out.geometry.wheel_diameter_um == 42000);
  REQUIRE(out.geometry.axle_length_um == in.axle_length_um);
  REQUIRE(out.mpc.horizon == 12);
  REQUIRE(out.mpc.period_us == 40000);
  REQUIRE(out.mpc.r_wheel.raw() == 1 << 12);
  REQUIRE(out.reference_period_us == in.reference_period_us);
  in.q_heading_q16 = 0x80000000U;  // above Q16's range
  REQUIRE_FALSE(core::toControllerParams(in, out));
}

TEST_CASE("the reported tracking error resolves sub-millimetre errors (against hypot in double)") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-5.0, -0.1);
  std::uniform_real_distribution<double> sign(-1.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double dx = std::copysign(std::pow(10.0, exponent(rng)), sign(rng));
    const double dy = std::copysign(std::pow(10.0, exponent(rng)), sign(rng));
    const core::Real rx = core::Real::fromRaw(static_cast<std::int32_t>(std::lround(dx * 1048576.0)));
    const core::Real ry = core::Real::fromRaw(static_cast<std::int32_t>(std::lround(dy * 1048576.0)));
    const double exact = std::hypot(static_cast<double>(rx.raw()), static_cast<double>(ry.raw())) / 1048576.0;
    const double got = static_cast<double>(core::errorDistance(rx, ry).raw()) / 1048576.0;
    worst = std::max(worst, std::abs(got - exact));
  }
  CHECK(worst <= 1.0 / 1048576.0 + 1.0 / 16384.0);
  // 0.5 mm in x alone: squaring in Q20 would have reported 0.
  const core::Real half_mm = core::Real::fromRaw(524);  // 0.4997 mm
  CHECK(static_cast<double>(core::errorDistance(half_mm, core::Real{}).raw()) / 1048576.0 ==
        Approx(524.0 / 1048576.0).margin(1.0 / 16384.0));
  CHECK(core::errorDistance(core::Real{}, core::Real{}).raw() == 0);
}
