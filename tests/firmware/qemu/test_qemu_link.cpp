// The robot firmware image (build/arm/images/pushgrasp-qemu.elf: the core behind the QEMU
// board) driven by the host link over its `tcp:` transport, QEMU's serial port:
// handshake, parameters, a reference streamed and executed against the board's step
// counters, telemetry, the link watchdog when the host goes silent, e-stop, recovery after
// kilobytes of random bytes, and the MPC instruction count under -icount shift=0.
//
// Every TEST_CASE boots its own QEMU (fresh firmware state). Without qemu-system-arm or the
// image each prints "SKIPPED: <why>" (CTest's SKIP_REGULAR_EXPRESSION).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "pushgrasp/link/channel.hpp"
#include "pushgrasp/link/fleet.hpp"
#include "pushgrasp/link/transport.hpp"
#include "pushgrasp/proto/messages.hpp"
#include "qemu_process.hpp"

namespace {

using namespace std::chrono_literals;
using pushgrasp::link::Fleet;
using pushgrasp::link::MessageChannel;
using pushgrasp::link::Transport;
namespace proto = pushgrasp::proto;
namespace test = pushgrasp::test;

constexpr std::uint8_t kNode = 1;
constexpr double kPi = 3.14159265358979323846;

#define SKIP_WITHOUT_QEMU(image)                              \
  do {                                                        \
    const std::string why = test::qemuUnavailable(image);     \
    if (!why.empty()) {                                       \
      std::printf("SKIPPED: %s\n", why.c_str());              \
      return;                                                 \
    }                                                         \
  } while (false)

std::string robotImage() { return test::firmwareImage("pushgrasp-qemu.elf"); }

std::unique_ptr<Transport> connect(const test::QemuProcess& qemu) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  for (;;) {
    try {
      return pushgrasp::link::openTransport(qemu.url());
    } catch (const pushgrasp::link::LinkError&) {
      if (std::chrono::steady_clock::now() > deadline || !qemu.running()) {
        throw;
      }
      std::this_thread::sleep_for(20ms);
    }
  }
}

/// Polls until a message of type T from kNode arrives; nullopt after `timeout`.
template <typename T>
std::optional<T> waitFor(MessageChannel& channel, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    for (const auto& in : channel.poll(20ms)) {
      if (in.node == kNode) {
        if (const T* m = std::get_if<T>(&in.message)) {
          return *m;
        }
      }
    }
  }
  return std::nullopt;
}

/// Ping until the robot answers. Bytes that reach QEMU's USART model before the firmware has
/// enabled it are dropped (as a real UART drops them before it is configured), so the first
/// Ping right after boot may be lost: retry, as the host link's handshake does.
std::optional<proto::Pong> handshake(MessageChannel& channel, std::uint16_t nonce) {
  for (int attempt = 0; attempt < 10; ++attempt) {
    channel.send(kNode, proto::Ping{proto::kProtocolVersion, nonce});
    if (auto pong = waitFor<proto::Pong>(channel, 300ms)) {
      return pong;
    }
  }
  return std::nullopt;
}

/// An arc: v = 0.05 m/s, ω = 0.5 rad/s (radius 0.1 m) from the origin heading +x, one point
/// every 20 ms.
struct Arc {
  double v = 0.05, omega = 0.5, period_s = 0.02;
  double x(double t) const { return v / omega * std::sin(omega * t); }
  double y(double t) const { return v / omega * (1 - std::cos(omega * t)); }
  std::vector<proto::ReferencePoint> points(int n) const {
    std::vector<proto::ReferencePoint> out;
    for (int i = 0; i < n; ++i) {
      const double t = i * period_s;
      proto::ReferencePoint p;
      p.x_m_q16 = static_cast<std::int32_t>(std::lround(x(t) * 65536));
      p.y_m_q16 = static_cast<std::int32_t>(std::lround(y(t) * 65536));
      p.theta_rad_q13 = static_cast<std::int16_t>(std::lround(std::remainder(omega * t, 2 * kPi) * 8192));
      p.v_m_per_s_q15 = static_cast<std::int16_t>(std::lround(v * 32768));
      p.omega_rad_per_s_q12 = static_cast<std::int16_t>(std::lround(omega * 4096));
      out.push_back(p);
    }
    return out;
  }
};

double metres(std::int32_t q16) { return q16 / 65536.0; }

/// Host time for a Fleet that holds still during each service() round and advances between
/// rounds (in the idle hook), as a simulated clock does.
struct SteppedClock {
  std::chrono::steady_clock::time_point epoch = std::chrono::steady_clock::now();
  std::uint64_t now_us = 1;
  void advance() {
    now_us = 1 + static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                                std::chrono::steady_clock::now() - epoch)
                                                .count());
  }
  Fleet::Clock fleetClock() {
    return [this] { return now_us; };
  }
};

/// Fleet settings with margins for a loaded CI machine (QEMU shares two cores with the
/// build): retries and liveness timeouts 2-3x the defaults.
pushgrasp::link::FleetConfig patientFleet() {
  pushgrasp::link::FleetConfig c{};
  c.retransmit_timeout_us = 100'000;
  c.max_retries = 60;
  c.robot_timeout_us = 3'000'000;
  c.start_lead_time_us = 500'000;
  return c;
}

/// Runs the fleet's service loop for `duration` (the host stays audible: beacons).
void serviceFor(Fleet& fleet, SteppedClock& clock, std::chrono::milliseconds duration) {
  const auto deadline = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < deadline) {
    fleet.service();
    std::this_thread::sleep_for(1ms);
    clock.advance();
  }
}

/// Starts a fleet run of `points` reference points and waits until the robot executes.
struct Run {
  test::QemuProcess qemu;
  std::unique_ptr<Transport> transport;
  SteppedClock clock;
  Fleet fleet;
  std::vector<proto::StatusReport> statuses;

  explicit Run(int points, test::QemuOptions options = {})
      : qemu(robotImage(), options),
        transport(connect(qemu)),
        fleet(*transport, patientFleet(), clock.fleetClock()) {
    fleet.setIdleHook([this] {
      std::this_thread::sleep_for(1ms);
      clock.advance();
    });
    fleet.addRobot(kNode, proto::Parameters{}, Arc{}.points(points));
    fleet.on_event = [](std::uint8_t node, const std::string& what) {
      std::printf("fleet event: node %u: %s\n", node, what.c_str());
    };
    fleet.on_status = [this](std::uint8_t node, const proto::StatusReport& s) {
      if (node == kNode) {
        if (std::getenv("PUSHGRASP_TEST_VERBOSE") != nullptr) {
          std::printf("status: state %d reason %d faults 0x%x fill %u index %u x %.4f y %.4f instr %u\n",
                      static_cast<int>(s.state), static_cast<int>(s.stop_reason), s.fault_flags,
                      s.buffer_fill_points, s.executing_index, metres(s.x_m_q16), metres(s.y_m_q16),
                      s.mpc_solve_instructions);
        }
        statuses.push_back(s);
      }
    };
  }
  void startAndWaitRunning(std::uint16_t min_index) {
    INFO(fleet.report());
    REQUIRE(fleet.connect(10'000'000));
    REQUIRE(fleet.start(10'000'000));
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < deadline) {
      serviceFor(fleet, clock, 20ms);
      if (!statuses.empty() && statuses.back().state == proto::RobotState::running &&
          statuses.back().executing_index >= min_index) {
        return;
      }
    }
    FAIL("the robot never ran past reference point " << min_index << "\n" << fleet.report());
  }
};

/// Connects, starts, closes the reference (Stop end_of_run: finish what is buffered, then
/// idle) and services the fleet until the robot reports the end of its reference.
bool runClosedReference(Fleet& fleet, SteppedClock& clock, const std::vector<proto::StatusReport>& statuses,
                        std::chrono::seconds timeout) {
  if (!fleet.connect(10'000'000) || !fleet.start(10'000'000)) {
    return false;
  }
  fleet.requestStop(proto::StopMode::end_of_run);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    serviceFor(fleet, clock, 20ms);
    if (!statuses.empty() && statuses.back().stop_reason == proto::StopReason::end_of_reference &&
        statuses.back().state == proto::RobotState::idle) {
      return true;
    }
  }
  return false;
}

}  // namespace

TEST_CASE("handshake: Pong with the protocol version and buffer capacity", "[qemu]") {
  SKIP_WITHOUT_QEMU(robotImage());
  test::QemuProcess qemu(robotImage());
  auto transport = connect(qemu);
  MessageChannel channel(*transport, Fleet::steadyClock());
  const auto pong = handshake(channel, 0xBEEF);
  REQUIRE(pong.has_value());
  CHECK(pong->nonce == 0xBEEF);
  CHECK(pong->protocol_version == proto::kProtocolVersion);
  CHECK(pong->buffer_capacity_points >= 64);
  CHECK(pong->max_chunk_points == proto::kMaxChunkPoints);
}

TEST_CASE("parameters: accepted, a repeat is a duplicate, out of range is rejected", "[qemu]") {
  SKIP_WITHOUT_QEMU(robotImage());
  test::QemuProcess qemu(robotImage());
  auto transport = connect(qemu);
  MessageChannel channel(*transport, Fleet::steadyClock());
  // The robot ignores everything but Ping and e-stop until a handshake of its version.
  REQUIRE(handshake(channel, 1).has_value());
  proto::Parameters p{};
  p.revision = 3;
  REQUIRE(channel.send(kNode, p));
  auto ack = waitFor<proto::Ack>(channel, 3000ms);
  REQUIRE(ack.has_value());
  CHECK(ack->acked_type == proto::MessageType::parameters);
  CHECK(ack->ref == 3);
  CHECK(ack->result == proto::AckResult::accepted);

  REQUIRE(channel.send(kNode, p));
  ack = waitFor<proto::Ack>(channel, 3000ms);
  REQUIRE(ack.has_value());
  CHECK(ack->result == proto::AckResult::duplicate);

  proto::Parameters bad = p;
  bad.revision = 4;
  bad.horizon = 0;  // the MPC needs N >= 1
  REQUIRE(channel.send(kNode, bad));
  ack = waitFor<proto::Ack>(channel, 3000ms);
  REQUIRE(ack.has_value());
  CHECK(ack->ref == 4);
  CHECK(ack->result == proto::AckResult::rejected);
}

TEST_CASE("a streamed reference is executed against the board's step counters", "[qemu]") {
  SKIP_WITHOUT_QEMU(robotImage());
  constexpr int kPoints = 150;  // 3 s; more than the prefill, so streaming continues in the run
  Run run(kPoints);
  INFO(run.fleet.report());
  REQUIRE(runClosedReference(run.fleet, run.clock, run.statuses, 20s));
  REQUIRE(!run.statuses.empty());

  // Telemetry: armed/running reports with an increasing executing index, then the end.
  // Without -icount QEMU's SysTick follows the host clock: under load (CI, ASan) a report was
  // seen with 0 instructions for its solve, so only some must be timed here; the instruction
  // count itself is checked under -icount below.
  std::uint16_t last_index = 0;
  bool saw_running = false;
  std::size_t timed_solves = 0;
  for (const auto& s : run.statuses) {
    if (s.state == proto::RobotState::running) {
      saw_running = true;
      CHECK(s.executing_index >= last_index);
      last_index = s.executing_index;
      timed_solves += s.mpc_solve_instructions > 0 ? 1 : 0;
      CHECK(metres(s.tracking_error_m_q16) < 0.01);
    }
  }
  CHECK(saw_running);
  CHECK(timed_solves > 0);
  CHECK(last_index > kPoints / 2);
  const proto::StatusReport& end = run.statuses.back();
  CHECK(end.stop_reason == proto::StopReason::end_of_reference);

  // The pose estimate is the odometry of the QEMU board's step counters (which step at the
  // commanded wheel speeds): it must end where the reference ends (closed form of the arc).
  const Arc arc;
  const double t_end = (kPoints - 1) * arc.period_s;
  CHECK(std::abs(metres(end.x_m_q16) - arc.x(t_end)) < 0.005);
  CHECK(std::abs(metres(end.y_m_q16) - arc.y(t_end)) < 0.005);
  CHECK(std::abs(end.theta_rad_q13 / 8192.0 - arc.omega * t_end) < 0.05);
}

TEST_CASE("link watchdog: a silent host makes the robot brake to a stop", "[qemu]") {
  SKIP_WITHOUT_QEMU(robotImage());
  Run run(500);  // 10 s: still running when the host goes quiet
  run.startAndWaitRunning(20);
  // The host goes silent: no beacons, no chunks; only listen.
  std::optional<proto::StatusReport> stopped;
  std::vector<proto::StatusReport> after;
  const auto silent_since = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - silent_since < 3000ms && after.size() < 3) {
    for (const auto& in : run.fleet.channel().poll(20ms)) {
      if (const auto* s = std::get_if<proto::StatusReport>(&in.message)) {
        if (!stopped && s->stop_reason == proto::StopReason::watchdog) {
          stopped = *s;
        } else if (stopped) {
          after.push_back(*s);
        }
      }
    }
  }
  REQUIRE(stopped.has_value());
  CHECK((stopped->fault_flags & proto::fault::watchdog) != 0);
  CHECK(stopped->state != proto::RobotState::running);
  // Braked: once stopped, the wheels (their step counters, via odometry) do not move.
  if (after.size() < 2) {
    // No telemetry while the host is silent: ask for it (a Ping does not restart a run).
    for (int i = 0; i < 2; ++i) {
      std::this_thread::sleep_for(300ms);
      run.fleet.channel().send(kNode, proto::Ping{proto::kProtocolVersion, static_cast<std::uint16_t>(i)});
      const auto s = waitFor<proto::StatusReport>(run.fleet.channel(), 1000ms);
      REQUIRE(s.has_value());
      after.push_back(*s);
    }
  }
  const auto& a = after[after.size() - 2];
  const auto& b = after.back();
  CHECK(a.x_m_q16 == b.x_m_q16);
  CHECK(a.y_m_q16 == b.y_m_q16);
  CHECK(b.state != proto::RobotState::running);
}

TEST_CASE("emergency stop acts on reception and the wheels stay still", "[qemu]") {
  SKIP_WITHOUT_QEMU(robotImage());
  Run run(500);
  run.startAndWaitRunning(20);
  REQUIRE(run.fleet.emergencyStop(9, 2'000'000));
  serviceFor(run.fleet, run.clock, 300ms);
  REQUIRE(!run.statuses.empty());
  const proto::StatusReport first = run.statuses.back();
  CHECK(first.state == proto::RobotState::fault);
  CHECK(first.stop_reason == proto::StopReason::emergency_stop);
  CHECK((first.fault_flags & proto::fault::emergency_stop) != 0);
  serviceFor(run.fleet, run.clock, 600ms);
  const proto::StatusReport later = run.statuses.back();
  CHECK(later.x_m_q16 == first.x_m_q16);
  CHECK(later.y_m_q16 == first.y_m_q16);
  CHECK(later.state == proto::RobotState::fault);
}

TEST_CASE("recovery after kilobytes of random bytes on the line", "[qemu]") {
  SKIP_WITHOUT_QEMU(robotImage());
  test::QemuProcess qemu(robotImage());
  auto transport = connect(qemu);
  std::mt19937 rng(2024);
  std::vector<std::uint8_t> junk(8192);
  for (auto& b : junk) {
    b = static_cast<std::uint8_t>(rng());
  }
  REQUIRE(transport->write(junk, 10000ms));
  {
    // Nothing the garbage contained may have been executed: the robot answers and is idle.
    MessageChannel channel(*transport, Fleet::steadyClock());
    const auto pong = handshake(channel, 0x0A0A);
    REQUIRE(pong.has_value());
    CHECK(pong->nonce == 0x0A0A);
  }
  // And a whole run still works on the same line.
  SteppedClock clock;
  Fleet fleet(*transport, patientFleet(), clock.fleetClock());
  fleet.setIdleHook([&clock] {
    std::this_thread::sleep_for(1ms);
    clock.advance();
  });
  fleet.addRobot(kNode, proto::Parameters{}, Arc{}.points(60));
  std::vector<proto::StatusReport> statuses;
  fleet.on_status = [&](std::uint8_t, const proto::StatusReport& s) { statuses.push_back(s); };
  REQUIRE(runClosedReference(fleet, clock, statuses, 20s));
  CHECK(statuses.front().state != proto::RobotState::running);  // idle/armed before the start
}

TEST_CASE("telemetry reports the MPC step in instructions under -icount shift=0", "[qemu]") {
  SKIP_WITHOUT_QEMU(robotImage());
  Run run(150, test::QemuOptions{true});
  run.startAndWaitRunning(40);
  std::vector<std::uint32_t> instructions;
  for (const auto& s : run.statuses) {
    if (s.state == proto::RobotState::running && s.mpc_solve_instructions > 0) {
      instructions.push_back(s.mpc_solve_instructions);
    }
  }
  REQUIRE(instructions.size() >= 2);
  // The solver has no data-dependent loops: every step costs about the same.
  const auto [lo, hi] = std::minmax_element(instructions.begin(), instructions.end());
  std::printf("MPC step in telemetry (N=20, K=20, -icount shift=0): %u..%u instructions\n", *lo, *hi);
  CHECK(*hi < *lo + *lo / 20);

  // An independent measurement of the same solve: the benchmark image times Mpc::solve
  // alone (same N, K) around its own cycle reads. The firmware's figure must agree.
  const std::string bench = test::firmwareImage("pushgrasp-qemu-mpcbench.elf");
  if (!test::qemuUnavailable(bench).empty()) {
    WARN("no benchmark image to cross-check against: " << test::qemuUnavailable(bench));
    return;
  }
  test::QemuProcess qemu(bench, test::QemuOptions{true});
  auto transport = connect(qemu);
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (text.find("done\n") == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    std::uint8_t buf[512];
    const std::size_t n = transport->read(buf, 100ms);
    text.append(reinterpret_cast<const char*>(buf), n);
  }
  const auto at = text.find("mpc N=20 K=20 ");
  REQUIRE(at != std::string::npos);
  const auto mean_at = text.find("mean=", at);
  REQUIRE(mean_at != std::string::npos);
  const double bench_mean = std::stod(text.substr(mean_at + 5));
  std::printf("MPC step in the benchmark image: %.0f instructions\n", bench_mean);
  CHECK(std::abs(*hi - bench_mean) < 0.05 * bench_mean);
}

TEST_CASE("the e-puck2 image boots in QEMU on its clock fallback and answers on USART3", "[qemu]") {
  // QEMU has no RCC model: the e-puck2 board's HSE and PLL never report ready, so its bounded
  // waits must time out and fall back to the 16 MHz HSI (and bxCAN's initialisation must
  // time out too) rather than hang. Its serial link, USART3, is QEMU's third -serial.
  const std::string image = test::firmwareImage("pushgrasp-epuck2.elf");
  SKIP_WITHOUT_QEMU(image);
  test::QemuOptions options{};
  options.serial_index = 2;
  test::QemuProcess qemu(image, options);
  auto transport = connect(qemu);
  MessageChannel channel(*transport, Fleet::steadyClock());
  const auto pong = handshake(channel, 0x2E2E);
  REQUIRE(pong.has_value());
  CHECK(pong->nonce == 0x2E2E);
  CHECK(pong->buffer_capacity_points >= 64);
}
