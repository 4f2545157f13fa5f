#include "pushgrasp/link/fleet.hpp"

#include <algorithm>
#include <csignal>
#include <random>
#include <sstream>
#include <stdexcept>

namespace pushgrasp::link {

using namespace pushgrasp::proto;

namespace {
// Times are stamped by separate clock reads, so a stamp can be a little after `now`.
std::uint64_t elapsed(std::uint64_t now, std::uint64_t then) { return then > now ? 0U : now - then; }
}  // namespace

const char* toString(RobotPhase phase) {
  switch (phase) {
    case RobotPhase::handshaking: return "handshaking";
    case RobotPhase::configuring: return "configuring";
    case RobotPhase::streaming: return "streaming";
    case RobotPhase::running: return "running";
    case RobotPhase::finished: return "finished";
    case RobotPhase::stopped: return "stopped";
    case RobotPhase::failed: return "failed";
  }
  return "?";
}

Fleet::Clock Fleet::steadyClock() {
  return [] {
    static const auto epoch = std::chrono::steady_clock::now();
    return static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - epoch).count());
  };
}

// Fresh per host session, so a robot that still remembers a previous session's revision or
// sequence numbers does not take new requests for repeats.
std::uint8_t Fleet::sessionByte() { return static_cast<std::uint8_t>(session_rng_() & 0xFFU); }

Fleet::Fleet(Transport& transport, FleetConfig config, Clock clock, ChannelOptions channel)
    : channel_(transport, clock, channel),
      config_(config),
      clock_(std::move(clock)),
      session_rng_(config.session_seed != 0 ? config.session_seed : std::random_device{}()) {
  parameters_revision_ = sessionByte();
  start_sequence_ = sessionByte();
  stop_sequence_ = sessionByte();
  idle_ = [this] {
    auto more = channel_.poll(std::chrono::milliseconds(1));
    inbox_.insert(inbox_.end(), more.begin(), more.end());
  };
}

namespace {
void checkPoints(const std::string& who, std::size_t first, std::span<const ReferencePoint> points) {
  constexpr std::int32_t lo = -(1 << 23);
  constexpr std::int32_t hi = (1 << 23) - 1;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ReferencePoint& p = points[i];
    for (const auto& [name, value] : {std::pair{"x_m_q16", p.x_m_q16}, std::pair{"y_m_q16", p.y_m_q16}}) {
      if (value < lo || value > hi) {
        throw std::invalid_argument(who + ": reference point " + std::to_string(first + i) + ": " + name + " = " +
                                    std::to_string(value) + " outside [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "] (±128 m)");
      }
    }
  }
}
}  // namespace

bool Fleet::updateReference(std::uint8_t node, std::uint32_t first, std::span<const ReferencePoint> points) {
  const auto it = robots_.find(node);
  if (it == robots_.end()) {
    throw std::out_of_range("robot " + std::to_string(node) + " is not in the fleet");
  }
  RobotSession& r = it->second;
  if (first < r.highest_sent || first + points.size() > r.reference.size()) {
    return false;
  }
  checkPoints("robot " + std::to_string(node), first, points);
  std::copy(points.begin(), points.end(), r.reference.begin() + static_cast<std::ptrdiff_t>(first));
  return true;
}

bool Fleet::sendExternalPose(std::uint8_t node, const ExternalPose& pose) { return send(node, pose); }

void Fleet::addRobot(std::uint8_t node, const Parameters& parameters, std::vector<ReferencePoint> reference) {
  const std::string who = "robot " + std::to_string(node);
  if (node == kBroadcastNode || node > kMaxNodeId) {
    throw std::invalid_argument(who + ": node id must be in [1, 127]");
  }
  if (robots_.count(node) != 0) {
    throw std::invalid_argument(who + ": added twice");
  }
  if (reference.empty() || reference.size() > 65535U) {
    throw std::invalid_argument(who + ": reference has " + std::to_string(reference.size()) +
                                " points, allowed [1, 65535]");
  }
  checkPoints(who, 0, reference);
  RobotSession r;
  r.node = node;
  r.parameters = parameters;
  r.parameters.revision = parameters_revision_++;
  r.reference = std::move(reference);
  r.nonce = static_cast<std::uint16_t>((sessionByte() << 8U) | sessionByte());
  r.last_heard_us = clock_();
  robots_.emplace(node, std::move(r));
}

const RobotSession& Fleet::robot(std::uint8_t node) const {
  const auto it = robots_.find(node);
  if (it == robots_.end()) {
    throw std::out_of_range("robot " + std::to_string(node) + " is not in the fleet");
  }
  return it->second;
}

std::vector<std::uint8_t> Fleet::nodes() const {
  std::vector<std::uint8_t> out;
  for (const auto& [node, r] : robots_) {
    out.push_back(node);
  }
  return out;
}

void Fleet::event(std::uint8_t node, const std::string& what) {
  if (on_event) {
    on_event(node, what);
  }
}

bool Fleet::send(std::uint8_t node, const Message& m) { return channel_.send(node, m); }

void Fleet::fail(RobotSession& r, const std::string& why) {
  if (r.phase == RobotPhase::failed) {
    return;
  }
  r.phase = RobotPhase::failed;
  r.failure = why;
  event(r.node, "failed: " + why);
  if (config_.estop_on_fault && !estop_sent_) {
    requestEmergencyStop(0xFF);
  }
}

void Fleet::requestStart() { start_requested_ = true; }

void Fleet::requestStop(StopMode mode) {
  stop_requested_ = true;
  stop_mode_ = mode;
  stop_sequence_ = static_cast<std::uint8_t>(stop_sequence_ + 1U);
  stop_sent_us_ = 0;
  stop_retries_ = 0;
  for (auto& [node, r] : robots_) {
    r.stop_acked = false;
  }
}

void Fleet::requestEmergencyStop(std::uint8_t reason) {
  const std::uint64_t now = clock_();
  estop_active_ = true;
  estop_sent_ = true;
  estop_reason_ = reason;
  estop_started_us_ = now;
  estop_last_us_ = now;
  for (auto& [node, r] : robots_) {
    r.estop_acked = false;
  }
  send(kBroadcastNode, EmergencyStop{reason});  // at once: it acts on reception
  event(kBroadcastNode, "emergency stop sent (reason " + std::to_string(reason) + ")");
}

void Fleet::sendChunk(RobotSession& r, std::uint16_t first, std::uint8_t count) {
  ReferenceChunk c{};
  c.first_index = first;
  c.count = count;
  for (std::size_t i = 0; i < count; ++i) {
    c.points[i] = r.reference[first + i];
  }
  send(r.node, c);
  ++r.counters.chunks_sent;
}

bool Fleet::inFlight(const RobotSession& r, std::uint32_t first) const {
  return std::any_of(r.in_flight.begin(), r.in_flight.end(),
                     [first](const RobotSession::InFlight& f) { return f.first == first; });
}

void Fleet::handleAck(RobotSession& r, const Ack& ack) {
  switch (ack.acked_type) {
    case MessageType::parameters:
      if (r.phase == RobotPhase::configuring && ack.ref == r.parameters.revision) {
        if (ack.result == AckResult::accepted || ack.result == AckResult::duplicate) {
          r.phase = RobotPhase::streaming;
          r.buffer_free = ack.buffer_free_points;
          r.acked_points = ack.next_expected_index;
          r.next_to_send = r.acked_points;
          event(r.node, "parameters accepted");
        } else {
          fail(r, "robot rejected the parameters");
        }
      }
      return;
    case MessageType::reference_chunk: {
      if (r.phase != RobotPhase::streaming && r.phase != RobotPhase::running) {
        return;
      }
      // Single-frame transfers carry no transfer CRC: never trust an ack that contradicts what
      // was sent (a robot cannot hold points that were never sent).
      if (ack.next_expected_index > r.highest_sent || ack.buffer_free_points > r.info.buffer_capacity_points ||
          ack.ref >= r.highest_sent) {
        ++r.counters.implausible;
        return;
      }
      if (ack.next_expected_index > r.acked_points) {
        r.acked_points = ack.next_expected_index;
        r.stall_retries = 0;
        if (++r.success_streak >= 4 && r.chunk_points < kMaxChunkPoints) {
          ++r.chunk_points;
          r.success_streak = 0;
        }
      }
      r.buffer_free = ack.buffer_free_points;
      auto rewind = [&r](std::uint32_t to) {
        r.next_to_send = std::min(r.next_to_send, to);
        std::erase_if(r.in_flight, [to](const RobotSession::InFlight& f) { return f.first >= to; });
      };
      switch (ack.result) {
        case AckResult::accepted:
        case AckResult::duplicate:
          std::erase_if(r.in_flight, [&ack](const RobotSession::InFlight& f) { return f.first == ack.ref; });
          // Anything below the robot's next expected index is in its buffer.
          std::erase_if(r.in_flight, [&r](const RobotSession::InFlight& f) {
            return static_cast<std::uint32_t>(f.first) + f.count <= r.acked_points;
          });
          break;
        case AckResult::gap: {
          // The robot got chunk `ref` but lacks `next_expected`. If `next_expected` went out
          // before `ref`, it is lost (or late): go back now. If it went out after (a rewind
          // already resent it), this report is stale.
          const auto lacking = std::find_if(r.in_flight.begin(), r.in_flight.end(), [&](const auto& f) {
            return f.first == ack.next_expected_index;
          });
          const auto got = std::find_if(r.in_flight.begin(), r.in_flight.end(), [&](const auto& f) {
            return f.first == ack.ref;
          });
          const bool stale = got == r.in_flight.end() || (lacking != r.in_flight.end() && lacking->sent_us > got->sent_us);
          if (!stale) {
            ++r.counters.gap_rewinds;
            rewind(ack.next_expected_index);
          }
          break;
        }
        case AckResult::buffer_full:
          ++r.counters.buffer_full;
          rewind(ack.ref);
          break;
        case AckResult::rejected:
          fail(r, "robot rejected reference chunk " + std::to_string(ack.ref));
          break;
      }
      return;
    }
    case MessageType::start:
      if (start_requested_ && ack.ref == start_sequence_) {
        if (ack.result == AckResult::accepted || ack.result == AckResult::duplicate) {
          if (!r.start_acked) {
            r.start_acked = true;
            if (r.phase == RobotPhase::streaming) {
              r.phase = RobotPhase::running;
            }
            event(r.node, "started");
          }
        } else {
          fail(r, "robot rejected the start");
        }
      }
      return;
    case MessageType::stop:
      if (stop_requested_ && ack.ref == stop_sequence_ && !r.stop_acked) {
        r.stop_acked = true;
        if (r.phase != RobotPhase::failed) {
          r.phase = RobotPhase::stopped;
        }
        event(r.node, "stopped");
      }
      return;
    case MessageType::emergency_stop:
      if (estop_sent_ && !r.estop_acked) {
        r.estop_acked = true;
        if (r.phase != RobotPhase::failed) {
          r.phase = RobotPhase::stopped;
        }
        event(r.node, "emergency stop acknowledged");
      }
      return;
    default:
      return;
  }
}

void Fleet::handle(const Incoming& in) {
  const auto it = robots_.find(in.node);
  if (it == robots_.end()) {
    return;
  }
  RobotSession& r = it->second;
  r.last_heard_us = clock_();
  if (const auto* pong = std::get_if<Pong>(&in.message)) {
    if (r.phase == RobotPhase::handshaking && pong->nonce == r.nonce) {
      if (pong->protocol_version != kProtocolVersion) {
        fail(r, "robot speaks protocol version " + std::to_string(pong->protocol_version) + ", host speaks " +
                    std::to_string(kProtocolVersion));
        return;
      }
      r.info = *pong;
      r.buffer_free = pong->buffer_capacity_points;
      r.phase = RobotPhase::configuring;
      r.request_sent_us = 0;
      r.request_retries = 0;
      event(r.node, "connected: firmware " + std::to_string(pong->firmware_version) + ", buffer " +
                        std::to_string(pong->buffer_capacity_points) + " points");
    }
    return;
  }
  if (const auto* ack = std::get_if<Ack>(&in.message)) {
    handleAck(r, *ack);
    return;
  }
  if (const auto* gap = std::get_if<GapRequest>(&in.message)) {
    // The gap ack that comes with every gap request does the rewinding; a request on its own
    // (nothing of it in flight) means the robot lost points it had not acknowledged.
    if ((r.phase == RobotPhase::streaming || r.phase == RobotPhase::running) && !inFlight(r, gap->from_index)) {
      ++r.counters.gap_rewinds;
      r.next_to_send = std::min<std::uint32_t>(r.next_to_send, gap->from_index);
      const std::uint32_t from = gap->from_index;
      std::erase_if(r.in_flight, [from](const RobotSession::InFlight& f) { return f.first >= from; });
      r.buffer_free = gap->buffer_free_points;
    }
    return;
  }
  if (const auto* status = std::get_if<StatusReport>(&in.message)) {
    r.last_status = *status;
    ++r.counters.status_reports;
    if (status->buffer_fill_points > r.info.buffer_capacity_points || status->executing_index > r.reference.size()) {
      ++r.counters.implausible;
      return;
    }
    if (r.phase == RobotPhase::streaming || r.phase == RobotPhase::running) {
      const std::uint16_t capacity = r.info.buffer_capacity_points;
      r.buffer_free = capacity > status->buffer_fill_points ? capacity - status->buffer_fill_points : 0U;
    }
    if (on_status) {
      on_status(r.node, *status);
    }
    if (r.phase == RobotPhase::running && status->stop_reason == StopReason::end_of_reference &&
        r.acked_points >= r.reference.size()) {
      r.phase = RobotPhase::finished;
      event(r.node, "finished its reference");
    } else if ((r.phase == RobotPhase::running || r.phase == RobotPhase::streaming) &&
               (status->state == RobotState::fault ||
                (status->state == RobotState::stopping && status->stop_reason != StopReason::host_stop))) {
      fail(r, "robot reports state " + std::to_string(static_cast<int>(status->state)) + ", stop reason " +
                  std::to_string(static_cast<int>(status->stop_reason)) + ", faults 0x" +
                  [&] {
                    std::ostringstream s;
                    s << std::hex << status->fault_flags;
                    return s.str();
                  }());
    }
    return;
  }
}

void Fleet::serviceRobot(RobotSession& r, std::uint64_t now) {
  if (r.phase == RobotPhase::failed || r.phase == RobotPhase::stopped || r.phase == RobotPhase::finished) {
    return;
  }
  // Any frame from the robot shows it alive, also one of a transfer that did not complete.
  const std::uint64_t heard = std::max(r.last_heard_us, channel_.lastFrameUs(r.node));
  const std::uint64_t silent_us = heard > now ? 0U : now - heard;  // heard may be after `now` was read
  if (silent_us > config_.robot_timeout_us) {
    fail(r, "silent for " + std::to_string(silent_us / 1000U) + " ms");
    return;
  }
  const bool due = r.request_sent_us == 0 || elapsed(now, r.request_sent_us) >= config_.retransmit_timeout_us;
  if (r.phase == RobotPhase::handshaking || r.phase == RobotPhase::configuring) {
    if (!due) {
      return;
    }
    if (r.request_retries > config_.max_retries) {
      fail(r, r.phase == RobotPhase::handshaking ? "no answer to the handshake" : "parameters not acknowledged");
      return;
    }
    if (r.phase == RobotPhase::handshaking) {
      send(r.node, Ping{kProtocolVersion, r.nonce});
    } else {
      send(r.node, r.parameters);
    }
    if (r.request_retries > 0) {
      ++r.counters.retransmissions;
    }
    r.request_sent_us = now;
    ++r.request_retries;
    return;
  }
  // streaming / running: go back on a timeout, then send new chunks into the window.
  if (!r.in_flight.empty() && elapsed(now, r.in_flight.front().sent_us) >= config_.retransmit_timeout_us) {
    if (++r.stall_retries > config_.max_retries) {
      fail(r, "reference point " + std::to_string(r.in_flight.front().first) + " not acknowledged after " +
                  std::to_string(config_.max_retries) + " retransmissions");
      return;
    }
    r.chunk_points = static_cast<std::uint8_t>(std::max(1, r.chunk_points / 2));
    r.success_streak = 0;
    r.next_to_send = std::min<std::uint32_t>(r.next_to_send, r.in_flight.front().first);
    r.in_flight.clear();
  }
  std::int64_t in_flight_points = 0;
  for (const auto& f : r.in_flight) {
    in_flight_points += f.count;
  }
  std::int64_t window = static_cast<std::int64_t>(r.buffer_free) - in_flight_points;
  std::uint32_t limit = static_cast<std::uint32_t>(r.reference.size());
  if (config_.max_ahead_points != 0) {
    // The point the robot tracks: its last report, or later by the bus clock once it runs
    // (reports come every telemetry period, the clock advances every round).
    std::uint32_t executing = r.last_status ? r.last_status->executing_index : 0U;
    if (r.start_acked && start_time_us_ != 0 && now > start_time_us_ && r.parameters.reference_period_us != 0) {
      const std::uint64_t by_clock = (now - start_time_us_) / r.parameters.reference_period_us;
      executing = std::max(executing, static_cast<std::uint32_t>(std::min<std::uint64_t>(by_clock, 0xFFFFFFFFU)));
    }
    limit = std::min(limit, executing + config_.max_ahead_points);
  }
  int burst = 0;
  while (r.next_to_send < limit && burst < 4) {
    const auto count = static_cast<std::uint8_t>(std::min<std::size_t>(r.chunk_points, limit - r.next_to_send));
    if (window < count) {
      break;
    }
    const auto first = static_cast<std::uint16_t>(r.next_to_send);
    sendChunk(r, first, count);
    if (first < r.highest_sent) {
      ++r.counters.retransmissions;
    }
    r.in_flight.push_back(RobotSession::InFlight{first, count, now, 0});
    r.next_to_send += count;
    r.highest_sent = std::max(r.highest_sent, r.next_to_send);
    window -= count;
    ++burst;
  }
}

bool Fleet::allReady() const {
  if (robots_.empty() || anyFailed()) {
    return false;
  }
  for (const auto& [node, r] : robots_) {
    if (r.phase != RobotPhase::streaming && r.phase != RobotPhase::running) {
      return false;
    }
    std::uint32_t want = std::min<std::uint32_t>(
        {config_.prefill_points, static_cast<std::uint32_t>(r.reference.size()), r.info.buffer_capacity_points});
    if (config_.max_ahead_points != 0) {
      want = std::min<std::uint32_t>(want, config_.max_ahead_points);
    }
    if (r.acked_points < want) {
      return false;
    }
  }
  return true;
}

bool Fleet::allStarted() const {
  return !robots_.empty() && std::all_of(robots_.begin(), robots_.end(), [](const auto& kv) {
    return kv.second.start_acked;
  });
}

bool Fleet::allFinished() const {
  return !robots_.empty() && std::all_of(robots_.begin(), robots_.end(), [](const auto& kv) {
    return kv.second.phase == RobotPhase::finished;
  });
}

bool Fleet::allStopped() const {
  return std::all_of(robots_.begin(), robots_.end(), [](const auto& kv) {
    const RobotSession& r = kv.second;
    return r.phase == RobotPhase::failed || r.phase == RobotPhase::finished || r.stop_acked || r.estop_acked;
  });
}

bool Fleet::anyFailed() const {
  return std::any_of(robots_.begin(), robots_.end(),
                     [](const auto& kv) { return kv.second.phase == RobotPhase::failed; });
}

void Fleet::service() {
  const std::uint64_t now = clock_();
  std::vector<Incoming> input;
  input.swap(inbox_);
  auto more = channel_.poll(std::chrono::milliseconds(0));
  input.insert(input.end(), more.begin(), more.end());
  for (const auto& in : input) {
    handle(in);
  }
  if (!beacon_sent_ || elapsed(now, last_beacon_us_) >= config_.beacon_period_us) {
    send(kBroadcastNode, TimeBeacon{now});
    beacon_sent_ = true;
    last_beacon_us_ = now;
  }
  if (estop_active_) {
    const bool all_acked = std::all_of(robots_.begin(), robots_.end(), [](const auto& kv) {
      return kv.second.estop_acked || kv.second.phase == RobotPhase::failed;
    });
    if (all_acked || elapsed(now, estop_started_us_) >= config_.estop_duration_us) {
      estop_active_ = false;
    } else if (elapsed(now, estop_last_us_) >= config_.estop_repeat_us) {
      send(kBroadcastNode, EmergencyStop{estop_reason_});
      estop_last_us_ = now;
    }
    return;  // nothing else goes out while e-stopping
  }
  if (estop_sent_) {
    return;
  }
  for (auto& [node, r] : robots_) {
    serviceRobot(r, now);
  }
  if (start_requested_ && !allStarted() && !stop_requested_) {
    if (start_time_us_ == 0 && allReady()) {
      start_time_us_ = now + config_.start_lead_time_us;
      start_sequence_ = static_cast<std::uint8_t>(start_sequence_ + 1U);
      start_sent_us_ = 0;
      event(kBroadcastNode, "start at bus time " + std::to_string(start_time_us_) + " us");
    }
    if (start_time_us_ != 0 && (start_sent_us_ == 0 || elapsed(now, start_sent_us_) >= config_.retransmit_timeout_us)) {
      if (start_retries_ > config_.max_retries) {
        for (auto& [node, r] : robots_) {
          if (!r.start_acked) {
            fail(r, "start not acknowledged");
          }
        }
      } else {
        send(kBroadcastNode, Start{start_time_us_, start_sequence_});
        start_sent_us_ = now;
        ++start_retries_;
      }
    }
  }
  if (stop_requested_ && !allStopped() && (stop_sent_us_ == 0 || elapsed(now, stop_sent_us_) >= config_.retransmit_timeout_us)) {
    if (stop_retries_ > config_.max_retries) {
      for (auto& [node, r] : robots_) {
        if (!r.stop_acked && r.phase != RobotPhase::finished) {
          fail(r, "stop not acknowledged");
        }
      }
    } else {
      send(kBroadcastNode, Stop{stop_sequence_, stop_mode_});
      stop_sent_us_ = now;
      ++stop_retries_;
    }
  }
}

bool Fleet::waitFor(const std::function<bool()>& done, std::uint64_t timeout_us) {
  const std::uint64_t deadline = clock_() + timeout_us;
  for (;;) {
    service();
    if (done()) {
      return true;
    }
    if (anyFailed() || clock_() >= deadline) {
      return false;
    }
    idle_();
  }
}

bool Fleet::connect(std::uint64_t timeout_us) {
  return waitFor([this] { return allReady(); }, timeout_us);
}

bool Fleet::start(std::uint64_t timeout_us) {
  requestStart();
  return waitFor([this] { return allStarted(); }, timeout_us);
}

bool Fleet::runToEnd(std::uint64_t timeout_us) {
  return waitFor([this] { return allFinished(); }, timeout_us);
}

bool Fleet::stop(std::uint64_t timeout_us) {
  requestStop();
  return waitFor([this] { return allStopped(); }, timeout_us);
}

bool Fleet::emergencyStop(std::uint8_t reason, std::uint64_t timeout_us) {
  requestEmergencyStop(reason);
  const std::uint64_t deadline = clock_() + timeout_us;
  for (;;) {
    service();
    const bool all = std::all_of(robots_.begin(), robots_.end(), [](const auto& kv) {
      return kv.second.estop_acked || kv.second.phase == RobotPhase::failed;
    });
    if (all) {
      return true;
    }
    if (clock_() >= deadline) {
      return false;
    }
    idle_();
  }
}

std::string Fleet::report() const {
  std::ostringstream out;
  for (const auto& [node, r] : robots_) {
    out << "robot " << static_cast<int>(node) << ": " << toString(r.phase) << ", " << r.acked_points << "/"
        << r.reference.size() << " points buffered, " << r.counters.chunks_sent << " chunks sent ("
        << r.counters.retransmissions << " retransmitted, " << r.counters.gap_rewinds << " gap rewinds), "
        << r.counters.status_reports << " status reports";
    if (!r.failure.empty()) {
      out << ", failure: " << r.failure;
    }
    out << '\n';
  }
  return out.str();
}

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onInterrupt(int) { g_interrupted = 1; }
}  // namespace

void installInterruptHandler() {
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
}

bool interruptRequested() { return g_interrupted != 0; }

}  // namespace pushgrasp::link
