#include "pushgrasp/link/slcan.hpp"

#include "hex.hpp"

#include <array>

namespace pushgrasp::link {

namespace {

using detail::decodeHexBytes;
using detail::hexValue;
constexpr const char* kHex = detail::kHexDigits;

std::optional<std::uint32_t> parseHex(std::string_view s) {
  std::uint32_t v = 0;
  for (const char c : s) {
    const int d = hexValue(c);
    if (d < 0) {
      return std::nullopt;
    }
    v = (v << 4U) | static_cast<std::uint32_t>(d);
  }
  return v;
}

}  // namespace

char slcanBitrateCode(std::uint32_t bitrate) {
  switch (bitrate) {
    case 10000: return '0';
    case 20000: return '1';
    case 50000: return '2';
    case 100000: return '3';
    case 125000: return '4';
    case 250000: return '5';
    case 500000: return '6';
    case 750000:
    case 800000: return '7';
    case 1000000: return '8';
    default: break;
  }
  throw LinkError("slcan: CAN bit rate " + std::to_string(bitrate) +
                  " not supported; allowed: 10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000");
}

std::string slcanEncode(const proto::CanFrame& frame) {
  std::string line;
  char letter = 0;
  if (frame.fd) {
    letter = frame.bit_rate_switch ? 'b' : 'd';
  } else {
    letter = frame.remote ? 'r' : 't';
  }
  if (frame.extended) {
    letter = static_cast<char>(letter - 'a' + 'A');
  }
  line += letter;
  const int digits = frame.extended ? 8 : 3;
  for (int i = digits - 1; i >= 0; --i) {
    line += kHex[(frame.id >> (4U * static_cast<unsigned>(i))) & 0xFU];
  }
  line += kHex[proto::canLengthToDlc(frame.len) & 0xFU];
  if (!frame.remote) {
    for (std::size_t i = 0; i < frame.len; ++i) {
      line += kHex[frame.data[i] >> 4U];
      line += kHex[frame.data[i] & 0xFU];
    }
  }
  line += '\r';
  return line;
}

std::optional<proto::CanFrame> slcanDecode(std::string_view line) {
  if (line.empty()) {
    return std::nullopt;
  }
  proto::CanFrame f{};
  const char letter = line[0];
  switch (letter) {
    case 't': break;
    case 'T': f.extended = true; break;
    case 'r': f.remote = true; break;
    case 'R': f.remote = true; f.extended = true; break;
    case 'd': f.fd = true; break;
    case 'D': f.fd = true; f.extended = true; break;
    case 'b': f.fd = true; f.bit_rate_switch = true; break;
    case 'B': f.fd = true; f.bit_rate_switch = true; f.extended = true; break;
    default: return std::nullopt;
  }
  const std::size_t digits = f.extended ? 8 : 3;
  if (line.size() < 1 + digits + 1) {
    return std::nullopt;
  }
  const auto id = parseHex(line.substr(1, digits));
  const int dlc = hexValue(line[1 + digits]);
  if (!id || dlc < 0 || *id > (f.extended ? 0x1FFFFFFFU : 0x7FFU)) {
    return std::nullopt;
  }
  if (!f.fd && dlc > 8) {
    return std::nullopt;
  }
  f.id = *id;
  f.len = f.fd ? proto::canDlcToLength(static_cast<std::uint8_t>(dlc)) : static_cast<std::uint8_t>(dlc);
  const std::string_view data = line.substr(2 + digits);
  if (f.remote) {
    return data.empty() ? std::optional<proto::CanFrame>(f) : std::nullopt;
  }
  if (data.size() != 2U * f.len) {
    return std::nullopt;
  }
  if (!decodeHexBytes(data, f.data.data(), f.len)) {
    return std::nullopt;
  }
  return f;
}

SlcanTransport::SlcanTransport(std::unique_ptr<Transport> serial, std::uint32_t bitrate, std::string name)
    : serial_(std::move(serial)), name_(std::move(name)) {
  const std::string setup = std::string("C\rS") + slcanBitrateCode(bitrate) + "\rO\r";
  if (!serial_->write(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(setup.data()), setup.size()),
                      std::chrono::milliseconds(500))) {
    throw LinkError("slcan " + name_ + ": adapter does not accept the set-up commands");
  }
}

SlcanTransport::~SlcanTransport() {
  try {
    const char close[] = "C\r";
    serial_->write(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(close), 2),
                   std::chrono::milliseconds(50));
  } catch (const LinkError&) {
    // the line is gone already
  }
}

bool SlcanTransport::send(const proto::CanFrame& frame, std::chrono::milliseconds timeout) {
  const std::string line = slcanEncode(frame);
  return serial_->write(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(line.data()), line.size()),
                        timeout);
}

std::optional<proto::CanFrame> SlcanTransport::takeLine() {
  for (;;) {
    std::size_t end = pending_.find_first_of("\r\a");
    if (end == std::string::npos) {
      if (pending_.size() > 256) {  // garbage without terminator
        pending_.clear();
        ++bad_lines_;
      }
      return std::nullopt;
    }
    const std::string line = pending_.substr(0, end);
    pending_.erase(0, end + 1);
    if (line.empty() || line == "z" || line == "Z") {
      continue;  // adapter acknowledgements
    }
    if (auto frame = slcanDecode(line)) {
      return frame;
    }
    // Echoed or foreign commands (S8, O, C, V...) and malformed lines.
    if (line.size() > 2 || (line[0] != 'S' && line[0] != 'O' && line[0] != 'C')) {
      ++bad_lines_;
    }
  }
}

std::optional<proto::CanFrame> SlcanTransport::receive(std::chrono::milliseconds timeout) {
  if (auto f = takeLine()) {
    return f;
  }
  std::array<std::uint8_t, 512> buf{};
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    const std::size_t n = serial_->read(buf, left.count() > 0 ? left : std::chrono::milliseconds(0));
    if (n == 0) {
      return std::nullopt;
    }
    pending_.append(reinterpret_cast<const char*>(buf.data()), n);
    if (auto f = takeLine()) {
      return f;
    }
    if (left.count() <= 0) {
      return std::nullopt;
    }
  }
}

}  // namespace pushgrasp::link
