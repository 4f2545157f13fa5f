// Robot sessions and a fleet: handshake (protocol version), parameter upload, streaming of the
// reference ahead of execution with flow control on each robot's buffer, synchronised start of
// all robots at a common bus time, heartbeats (time beacons) and robot liveness, telemetry
// callbacks, orderly stop and emergency stop.
//
// The Fleet is a non-blocking state machine: service() does one round of work (read input,
// handle acks, retransmit, stream, beacon, check liveness) and returns. The blocking helpers
// (connect, start, runToEnd, stop) loop over service() and an idle hook — by default a short
// wait on the transport; the emulator and tests set a hook that advances simulated time.
//
// Reliability: parameters, chunks, start and stop are retransmitted (as new transfers) every
// retransmit_timeout_us until acknowledged, at most max_retries times in a row without
// progress; then the robot is failed. Chunks are go-back-N: a timeout, a gap ack, a gap request
// or a buffer-full ack rewinds that robot's stream to the first index it lacks, and a timeout
// also halves the points per chunk (fewer frames per transfer on a lossy bus; +1 point after
// every 4 acknowledged chunks, up to kMaxChunkPoints). Flow control: chunks go out only while
// they fit the robot's last reported free buffer (Ack or Status) minus the points in flight. A robot silent
// for robot_timeout_us is failed. With estop_on_fault, a failed robot e-stops the whole team.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "pushgrasp/link/channel.hpp"
#include "pushgrasp/proto/messages.hpp"

namespace pushgrasp::link {

struct FleetConfig {
  std::uint32_t retransmit_timeout_us = 50'000;
  int max_retries = 40;
  std::uint32_t beacon_period_us = 50'000;        ///< host heartbeat and bus time (4 per watchdog)
  std::uint32_t robot_timeout_us = 1'000'000;     ///< robot silent this long: failed
  std::uint32_t start_lead_time_us = 200'000;     ///< start time = now + lead time
  std::uint16_t prefill_points = 64;              ///< buffered points per robot before start
  /// Stream at most this many points ahead of the point a robot executes (its last report,
  /// or the bus clock since the start if that is later; 0: as far as its buffer allows). Small values keep unsent points open to updateReference() (e.g.
  /// object feedback) at the price of less slack against losses.
  std::uint16_t max_ahead_points = 0;
  bool estop_on_fault = true;                     ///< a failed robot e-stops every robot
  std::uint32_t estop_repeat_us = 20'000;         ///< e-stop resent until acked by all ...
  std::uint32_t estop_duration_us = 500'000;      ///< ... or for this long
  /// Seed of the session's nonces, parameter revision and start/stop sequence numbers; 0 draws
  /// them from std::random_device. Set it (e.g. the emulator) for byte-identical logs.
  std::uint64_t session_seed = 0;
};

enum class RobotPhase {
  handshaking,   ///< Ping sent, waiting for Pong
  configuring,   ///< Parameters sent, waiting for Ack
  streaming,     ///< configured; reference chunks flowing
  running,       ///< started
  finished,      ///< reported end of reference
  stopped,       ///< stopped by the host (stop or e-stop)
  failed,
};
const char* toString(RobotPhase phase);

struct RobotCounters {
  std::uint64_t chunks_sent = 0;
  std::uint64_t retransmissions = 0;
  std::uint64_t gap_rewinds = 0;
  std::uint64_t buffer_full = 0;
  std::uint64_t status_reports = 0;
  std::uint64_t implausible = 0;  ///< acks / status contradicting what was sent (dropped)
};

struct RobotSession {
  std::uint8_t node = 0;
  RobotPhase phase = RobotPhase::handshaking;
  proto::Parameters parameters{};
  std::vector<proto::ReferencePoint> reference;
  proto::Pong info{};                 ///< from the handshake
  std::optional<proto::StatusReport> last_status;
  std::string failure;                ///< why it failed, for the report
  RobotCounters counters{};
  // streaming state
  std::uint32_t acked_points = 0;     ///< robot's next_expected_index (all below are buffered)
  std::uint32_t next_to_send = 0;
  std::uint32_t buffer_free = 0;      ///< last reported room
  struct InFlight {
    std::uint16_t first = 0;
    std::uint8_t count = 0;
    std::uint64_t sent_us = 0;
    int retries = 0;
  };
  std::deque<InFlight> in_flight;     ///< sent, not acknowledged, in index order
  std::uint8_t chunk_points = proto::kMaxChunkPoints;  ///< AIMD: halved on a timeout, +1 after 4 acks
  int success_streak = 0;
  int stall_retries = 0;              ///< timeouts in a row without progress
  std::uint32_t highest_sent = 0;     ///< one past the highest index ever sent
  // pending single request (ping / parameters)
  std::uint64_t request_sent_us = 0;
  int request_retries = 0;
  std::uint16_t nonce = 0;
  std::uint64_t last_heard_us = 0;
  bool start_acked = false;
  bool stop_acked = false;
  bool estop_acked = false;
};

class Fleet {
 public:
  using Clock = std::function<std::uint64_t()>;
  /// Microseconds of std::chrono::steady_clock since the first call.
  static Clock steadyClock();

  Fleet(Transport& transport, FleetConfig config = {}, Clock clock = steadyClock(), ChannelOptions channel = {});

  /// Adds a robot with its parameters and whole reference (≤ 65 535 points; each point must
  /// fit the wire format). Throws std::invalid_argument naming the node and the bad field.
  void addRobot(std::uint8_t node, const proto::Parameters& parameters, std::vector<proto::ReferencePoint> reference);

  /// One round of work; never blocks (reads with a zero timeout).
  void service();

  /// Replaces reference points first .. first+points.size()-1 of a robot. Only points never
  /// sent can change (so a retransmission never differs from what the robot may already hold):
  /// returns false, changing nothing, if `first` is below the robot's highest sent index or the
  /// range leaves the reference. Throws std::invalid_argument for a point outside the wire range.
  bool updateReference(std::uint8_t node, std::uint32_t first, std::span<const proto::ReferencePoint> points);
  /// First reference index of a robot that has not been sent yet (updatable from there on).
  std::uint32_t firstUnsentIndex(std::uint8_t node) const { return robot(node).highest_sent; }
  /// Sends an external pose (motion capture) to one robot; not acknowledged (the next one
  /// supersedes it). false if the transport did not take it.
  bool sendExternalPose(std::uint8_t node, const proto::ExternalPose& pose);

  /// Requests (non-blocking; service() does the work).
  void requestStart();
  void requestStop(proto::StopMode mode = proto::StopMode::brake);
  void requestEmergencyStop(std::uint8_t reason);

  /// Conditions.
  bool allReady() const;     ///< every robot configured and prefilled (or fully streamed)
  bool allStarted() const;   ///< every robot acknowledged the start
  bool allFinished() const;  ///< every robot finished its reference
  bool allStopped() const;   ///< every robot acknowledged stop or e-stop
  bool anyFailed() const;
  bool emergencyStopped() const { return estop_active_ || estop_sent_; }

  /// Blocking helpers: loop service() + idle hook until the condition or the timeout (in clock
  /// microseconds). Return false on timeout or if a robot failed.
  bool connect(std::uint64_t timeout_us);
  bool start(std::uint64_t timeout_us);
  bool runToEnd(std::uint64_t timeout_us);
  bool stop(std::uint64_t timeout_us);
  bool emergencyStop(std::uint8_t reason, std::uint64_t timeout_us);

  /// Called between service() rounds by the blocking helpers. Default: wait up to 1 ms for input.
  void setIdleHook(std::function<void()> idle) { idle_ = std::move(idle); }
  std::function<void(std::uint8_t node, const proto::StatusReport&)> on_status;
  std::function<void(std::uint8_t node, const std::string& event)> on_event;

  const RobotSession& robot(std::uint8_t node) const;
  std::vector<std::uint8_t> nodes() const;
  std::uint64_t startTimeUs() const { return start_time_us_; }
  std::uint64_t now() const { return clock_(); }
  const FleetConfig& config() const { return config_; }
  /// Human-readable summary: one line per robot (phase, failure, counters).
  std::string report() const;
  MessageChannel& channel() { return channel_; }

 private:
  bool waitFor(const std::function<bool()>& done, std::uint64_t timeout_us);
  void handle(const Incoming& in);
  void handleAck(RobotSession& r, const proto::Ack& ack);
  bool inFlight(const RobotSession& r, std::uint32_t first) const;
  void serviceRobot(RobotSession& r, std::uint64_t now);
  void sendChunk(RobotSession& r, std::uint16_t first, std::uint8_t count);
  void fail(RobotSession& r, const std::string& why);
  void event(std::uint8_t node, const std::string& what);
  bool send(std::uint8_t node, const proto::Message& m);

  MessageChannel channel_;
  FleetConfig config_;
  Clock clock_;
  std::map<std::uint8_t, RobotSession> robots_;
  std::function<void()> idle_;
  std::vector<Incoming> inbox_;
  std::uint64_t last_beacon_us_ = 0;
  bool beacon_sent_ = false;
  bool start_requested_ = false;
  std::uint64_t start_time_us_ = 0;
  std::uint8_t start_sequence_ = 0;
  std::uint64_t start_sent_us_ = 0;
  int start_retries_ = 0;
  bool stop_requested_ = false;
  proto::StopMode stop_mode_ = proto::StopMode::brake;
  std::uint8_t stop_sequence_ = 0;
  std::uint64_t stop_sent_us_ = 0;
  int stop_retries_ = 0;
  bool estop_active_ = false;
  bool estop_sent_ = false;
  std::uint8_t estop_reason_ = 0;
  std::uint64_t estop_started_us_ = 0;
  std::uint64_t estop_last_us_ = 0;
  std::uint8_t parameters_revision_ = 1;
  std::mt19937_64 session_rng_;
  std::uint8_t sessionByte();
};

/// SIGINT (Ctrl-C) → a flag the caller's loop polls to e-stop the fleet. Installs the handler
/// once; interruptRequested() stays true after the first Ctrl-C.
void installInterruptHandler();
bool interruptRequested();

}  // namespace pushgrasp::link
