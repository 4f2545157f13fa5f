#include "pushgrasp/link/candump_log.hpp"

#include "hex.hpp"

#include <cstdio>
#include <stdexcept>

namespace pushgrasp::link {

namespace {
using detail::decodeHexBytes;
using detail::hexValue;
constexpr const char* kHex = detail::kHexDigits;
}  // namespace

std::string formatCandumpLine(std::uint64_t time_us, std::string_view interface, const proto::CanFrame& frame) {
  char stamp[40];
  std::snprintf(stamp, sizeof stamp, "(%010llu.%06llu) ", static_cast<unsigned long long>(time_us / 1000000U),
                static_cast<unsigned long long>(time_us % 1000000U));
  std::string line = stamp;
  line += interface;
  line += ' ';
  const int digits = frame.extended ? 8 : 3;
  for (int i = digits - 1; i >= 0; --i) {
    line += kHex[(frame.id >> (4U * static_cast<unsigned>(i))) & 0xFU];
  }
  line += '#';
  if (frame.remote && !frame.fd) {
    line += 'R';
    return line;
  }
  if (frame.fd) {
    line += '#';
    line += kHex[frame.bit_rate_switch ? 1 : 0];
  }
  for (std::size_t i = 0; i < frame.len; ++i) {
    line += kHex[frame.data[i] >> 4U];
    line += kHex[frame.data[i] & 0xFU];
  }
  return line;
}

std::optional<LoggedFrame> parseCandumpLine(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) {
    line.remove_suffix(1);
  }
  if (line.size() < 4 || line[0] != '(') {
    return std::nullopt;
  }
  const auto close = line.find(')');
  const auto dot = line.find('.');
  if (close == std::string_view::npos || dot == std::string_view::npos || dot > close) {
    return std::nullopt;
  }
  if (dot < 2 || dot > 13) {
    return std::nullopt;  // 1..12 digits of seconds
  }
  LoggedFrame out;
  std::uint64_t sec = 0;
  std::uint64_t usec = 0;
  for (std::size_t i = 1; i < dot; ++i) {
    if (line[i] < '0' || line[i] > '9') {
      return std::nullopt;
    }
    sec = sec * 10U + static_cast<std::uint64_t>(line[i] - '0');
  }
  if (close - dot - 1 != 6) {
    return std::nullopt;
  }
  for (std::size_t i = dot + 1; i < close; ++i) {
    if (line[i] < '0' || line[i] > '9') {
      return std::nullopt;
    }
    usec = usec * 10U + static_cast<std::uint64_t>(line[i] - '0');
  }
  out.time_us = sec * 1000000U + usec;
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest[0] != ' ') {
    return std::nullopt;
  }
  rest.remove_prefix(1);
  const auto space = rest.find(' ');
  if (space == std::string_view::npos || space == 0) {
    return std::nullopt;
  }
  out.interface = std::string(rest.substr(0, space));
  std::string_view frame = rest.substr(space + 1);
  const auto hash = frame.find('#');
  if (hash != 3 && hash != 8) {
    return std::nullopt;
  }
  proto::CanFrame& f = out.frame;
  f.extended = hash == 8;
  for (std::size_t i = 0; i < hash; ++i) {
    const int d = hexValue(frame[i]);
    if (d < 0) {
      return std::nullopt;
    }
    f.id = (f.id << 4U) | static_cast<std::uint32_t>(d);
  }
  if (f.id > (f.extended ? 0x1FFFFFFFU : 0x7FFU)) {
    return std::nullopt;
  }
  std::string_view data = frame.substr(hash + 1);
  if (!data.empty() && data[0] == '#') {
    if (data.size() < 2) {
      return std::nullopt;
    }
    const int flags = hexValue(data[1]);
    if (flags < 0) {
      return std::nullopt;
    }
    f.fd = true;
    f.bit_rate_switch = (flags & 1) != 0;
    data.remove_prefix(2);
  } else if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {
    f.remote = true;
    return out;
  }
  if (data.size() % 2 != 0 || data.size() / 2 > (f.fd ? 64U : 8U)) {
    return std::nullopt;
  }
  f.len = static_cast<std::uint8_t>(data.size() / 2);
  if (!proto::isValidCanLength(f.len, f.fd)) {
    return std::nullopt;
  }
  if (!decodeHexBytes(data, f.data.data(), f.len)) {
    return std::nullopt;
  }
  return out;
}

std::vector<LoggedFrame> readCandumpLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("candump log " + path + ": cannot open");
  }
  std::vector<LoggedFrame> frames;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) {
      continue;
    }
    auto f = parseCandumpLine(line);
    if (!f) {
      throw std::runtime_error("candump log " + path + ":" + std::to_string(number) +
                               ": not a '(sec.usec) iface ID#DATA' line");
    }
    frames.push_back(std::move(*f));
  }
  return frames;
}

TrafficLog::TrafficLog(const std::string& path) : out_(path) {
  if (!out_) {
    throw std::runtime_error("traffic log " + path + ": cannot open for writing");
  }
}

void TrafficLog::write(std::uint64_t time_us, std::string_view interface, const proto::CanFrame& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  out_ << formatCandumpLine(time_us, interface, frame) << '\n';
  ++lines_;
}

void TrafficLog::flush() {
  std::lock_guard<std::mutex> lock(mutex_);
  out_.flush();
}

}  // namespace pushgrasp::link
