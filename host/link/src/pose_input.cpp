#include "pushgrasp/link/pose_input.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <limits>
#include <utility>

namespace pushgrasp::link {

namespace {

constexpr const char* kPoseForms = "udp:PORT, udp:HOST:PORT, stdin (or -), fd:N";
constexpr const char* kFieldNames[4] = {"x", "y", "theta", "age_ms"};

bool isBlank(char c) { return c == ' ' || c == '\t'; }

std::string errnoText(int err) { return std::string(std::strerror(err)); }

// A token as it may appear in a message: at most 40 characters, non-printable bytes as \xNN.
std::string quoted(std::string_view token) {
  std::string out = "'";
  const std::size_t shown = token.size() > 40 ? 40 : token.size();
  for (std::size_t i = 0; i < shown; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned>(c));
      out += hex;
    }
  }
  if (shown < token.size()) {
    out += "...";
  }
  return out + "'";
}

// Shortest text that reads back as the same double ("150", "0.25", "1e+300").
std::string numberText(double v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return ec == std::errc{} ? std::string(buf.data(), end) : std::string("?");
}

// Parses a whole token as a double (locale independent); sets error on failure.
std::optional<double> parseField(std::string_view token, std::size_t index, std::string& error) {
  const std::string what = "field " + std::to_string(index + 1) + " (" + kFieldNames[index] + ") ";
  std::string_view digits = token;
  if (!digits.empty() && digits.front() == '+') {
    digits.remove_prefix(1);  // from_chars does not take a '+'; "+-1" stays an error below
    if (!digits.empty() && (digits.front() == '-' || digits.front() == '+')) {
      digits = token;
    }
  }
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range && end == digits.data() + digits.size()) {
    error = what + quoted(token) + " is out of the range of a double";
    return std::nullopt;
  }
  if (ec != std::errc{} || end != digits.data() + digits.size() || digits.empty()) {
    error = what + quoted(token) + " is not a number (decimal, '.' as the decimal point, e.g. 1.25 or -3e-2)";
    return std::nullopt;
  }
  if (!std::isfinite(value)) {
    error = what + quoted(token) + " is not finite (nan and inf are not allowed)";
    return std::nullopt;
  }
  return value;
}

bool checkRange(double value, double lo, double hi, std::size_t index, const char* unit, std::string& error) {
  if (value >= lo && value <= hi) {
    return true;
  }
  error = "field " + std::to_string(index + 1) + " (" + kFieldNames[index] + ") = " + numberText(value) + " " +
          unit + " is outside the allowed range [" + numberText(lo) + ", " + numberText(hi) + "] " + unit;
  return false;
}

std::string sockaddrText(const sockaddr_in& a) {
  char text[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &a.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(a.sin_port));
}

// Counts one line and keeps it as the newest pose, or records why it was rejected.
void countLine(PoseInputCounters& counters, const std::string& where, std::string_view line,
               std::optional<PoseFix>& newest) {
  std::string error;
  const std::optional<PoseFix> fix = parsePoseLine(line, error);
  if (!fix && error.empty()) {
    return;  // blank or comment
  }
  ++counters.lines;
  if (fix) {
    ++counters.accepted;
    newest = fix;
  } else {
    ++counters.rejected;
    counters.last_error = where + ": " + error;
  }
}

}  // namespace

std::optional<PoseFix> parsePoseLine(std::string_view line, std::string& error) {
  error.clear();
  if (!line.empty() && line.back() == '\r') {
    line.remove_suffix(1);
  }
  if (line.size() > kPoseLineMaxChars) {
    error = "line of " + std::to_string(line.size()) + " characters is longer than the allowed " +
            std::to_string(kPoseLineMaxChars);
    return std::nullopt;
  }
  std::size_t i = 0;
  while (i < line.size() && isBlank(line[i])) {
    ++i;
  }
  if (i == line.size() || line[i] == '#') {
    return std::nullopt;
  }

  // Tokens: separated by blanks, or by one comma with optional blanks around it.
  // Either every gap between fields holds a comma or none does: "1,5 2 3" (a decimal comma)
  // must not read as four fields.
  std::array<std::string_view, 4> fields{};
  std::size_t count = 0;
  std::size_t comma_gaps = 0;
  bool need_token = true;  // at the start and after a comma a field must follow
  while (i < line.size()) {
    if (line[i] == ',') {
      if (need_token) {
        error = "empty field " + std::to_string(count + 1) +
                " (a leading comma or two commas in a row); separate x y theta [age_ms] by spaces, tabs or one comma";
        return std::nullopt;
      }
      need_token = true;
      ++comma_gaps;
      ++i;
    } else if (isBlank(line[i])) {
      ++i;
    } else {
      const std::size_t start = i;
      while (i < line.size() && line[i] != ',' && !isBlank(line[i])) {
        ++i;
      }
      if (count < fields.size()) {
        fields[count] = line.substr(start, i - start);
      }
      ++count;
      need_token = false;
    }
  }
  if (need_token) {
    error = "empty field " + std::to_string(count + 1) +
            " (a trailing comma); separate x y theta [age_ms] by spaces, tabs or one comma";
    return std::nullopt;
  }
  if (comma_gaps != 0 && comma_gaps + 1 != count) {
    error = "mixed separators: " + std::to_string(comma_gaps) + " of the " + std::to_string(count - 1) +
            " gaps between fields hold a comma; use commas between all fields or none ('.' is the decimal point)";
    return std::nullopt;
  }
  if (count != 3 && count != 4) {
    error = "expected 3 or 4 numbers: x y theta [age_ms], got " + std::to_string(count);
    return std::nullopt;
  }

  std::array<double, 4> v{0.0, 0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < count; ++k) {
    const std::optional<double> value = parseField(fields[k], k, error);
    if (!value) {
      return std::nullopt;
    }
    v[k] = *value;
  }
  if (!checkRange(v[0], -kPoseMaxAbsPosition_m, kPoseMaxAbsPosition_m, 0, "m", error) ||
      !checkRange(v[1], -kPoseMaxAbsPosition_m, kPoseMaxAbsPosition_m, 1, "m", error) ||
      !checkRange(v[2], -kPoseMaxAbsTheta_rad, kPoseMaxAbsTheta_rad, 2, "rad", error) ||
      !checkRange(v[3], 0.0, kPoseMaxAge_ms, 3, "ms", error)) {
    return std::nullopt;
  }
  PoseFix fix;
  fix.x = v[0];
  fix.y = v[1];
  fix.theta = v[2];
  fix.age_s = v[3] / 1000.0;
  return fix;
}

// ---------------------------------------------------------------------------------------------
// UDP

UdpPoseInput::UdpPoseInput(const std::string& host, std::uint16_t port, const std::string& url)
    : buffer_(65536) {
  const std::string where = "pose input '" + url + "'";
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* result = nullptr;
  const std::string service = std::to_string(port);
  const int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &result);
  if (rc != 0 || result == nullptr) {
    throw LinkError(where + ": cannot resolve '" + host + "' to an IPv4 address: " + ::gai_strerror(rc) +
                    " (give a numeric address such as 127.0.0.1, or udp:PORT for every interface)");
  }
  sockaddr_in addr{};
  std::memcpy(&addr, result->ai_addr, sizeof addr);
  ::freeaddrinfo(result);

  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    throw LinkError(where + ": cannot create a UDP socket: " + errnoText(errno));
  }
  // No SO_REUSEADDR: on UDP it would let a second program share the port and split the poses.
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    std::string hint;
    if (err == EADDRINUSE) {
      hint = " (another program or pose input already uses this port: stop it or choose another port)";
    } else if (err == EADDRNOTAVAIL) {
      hint = " (the address is not one of this machine's: use 127.0.0.1, an interface's address, or udp:PORT)";
    } else if (err == EACCES) {
      hint = " (ports below 1024 need privileges: choose a port in [1024, 65535])";
    }
    throw LinkError(where + ": cannot bind " + sockaddrText(addr) + ": " + errnoText(err) + hint);
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw LinkError(where + ": getsockname failed: " + errnoText(err));
  }
  char text[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &bound.sin_addr, text, sizeof text);
  address_ = text;
  port_ = ntohs(bound.sin_port);
}

UdpPoseInput::~UdpPoseInput() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

std::string UdpPoseInput::describe() const { return "udp:" + address_ + ":" + std::to_string(port_); }

std::optional<PoseFix> UdpPoseInput::poll() {
  std::optional<PoseFix> newest;
  for (std::size_t n = 0; n < kMaxDatagramsPerPoll; ++n) {
    sockaddr_in from{};
    socklen_t from_len = sizeof from;
    const ssize_t got = ::recvfrom(fd_, buffer_.data(), buffer_.size(), MSG_TRUNC,
                                   reinterpret_cast<sockaddr*>(&from), &from_len);
    if (got < 0) {
      if (errno == EINTR) {
        continue;
      }
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        break;
      }
      if (errno == ECONNREFUSED) {
        continue;  // an ICMP error for an earlier send on this socket; nothing to read
      }
      throw LinkError(describe() + ": recvfrom failed: " + errnoText(errno));
    }
    ++datagrams_;
    const std::string source = describe() + " datagram " + std::to_string(datagrams_) + " from " + sockaddrText(from);
    const auto size = static_cast<std::size_t>(got);
    if (size > buffer_.size()) {  // MSG_TRUNC reports the real length (not possible over IPv4)
      ++counters_.lines;
      ++counters_.rejected;
      counters_.last_error = source + " line 1: datagram of " + std::to_string(size) + " bytes is longer than " +
                             std::to_string(buffer_.size());
      continue;
    }
    std::string_view rest(buffer_.data(), size);
    std::size_t line_number = 0;
    while (!rest.empty()) {
      const std::size_t nl = rest.find('\n');
      const std::string_view line = rest.substr(0, nl);
      ++line_number;
      countLine(counters_, source + " line " + std::to_string(line_number), line, newest);
      rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    }
  }
  return newest;
}

// ---------------------------------------------------------------------------------------------
// File descriptors

FdPoseInput::FdPoseInput(int fd, std::string name, bool owns_fd) : fd_(fd), name_(std::move(name)), owns_fd_(owns_fd) {
  if (fd_ < 0 || ::fcntl(fd_, F_GETFL) < 0) {
    throw LinkError("pose input '" + name_ + "': descriptor " + std::to_string(fd_) +
                    " is not open: " + errnoText(fd_ < 0 ? EBADF : errno) +
                    " (open it in the shell first, e.g. `3< file` or `3< <(command)`)");
  }
}

FdPoseInput::~FdPoseInput() {
  if (owns_fd_) {
    ::close(fd_);
  }
}

void FdPoseInput::takeLine(std::string_view line, std::optional<PoseFix>& newest) {
  ++line_number_;
  countLine(counters_, name_ + " line " + std::to_string(line_number_), line, newest);
}

std::optional<PoseFix> FdPoseInput::poll() {
  std::optional<PoseFix> newest;
  std::array<char, 4096> chunk{};
  std::size_t total = 0;
  while (!closed_ && total < kMaxBytesPerPoll) {
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, 0);
    if (ready < 0) {
      if (errno == EINTR) {
        continue;
      }
      throw LinkError(name_ + ": poll failed: " + errnoText(errno));
    }
    if (ready == 0) {
      break;  // nothing more now
    }
    if ((p.revents & POLLNVAL) != 0) {
      throw LinkError(name_ + ": descriptor " + std::to_string(fd_) + " is not open (closed by someone else?)");
    }
    // POLLIN, POLLHUP or POLLERR: read() does not block now and says which.
    const ssize_t got = ::read(fd_, chunk.data(), chunk.size());
    if (got < 0) {
      if (errno == EINTR) {
        continue;
      }
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        break;  // a descriptor someone else made non-blocking, drained meanwhile
      }
      throw LinkError(name_ + ": read failed: " + errnoText(errno));
    }
    if (got == 0) {
      closed_ = true;
      break;
    }
    const auto size = static_cast<std::size_t>(got);
    total += size;
    std::string_view data(chunk.data(), size);
    while (!data.empty()) {
      const std::size_t nl = data.find('\n');
      const std::string_view piece = data.substr(0, nl);
      if (skipping_long_line_) {
        // The line was already rejected as too long: drop its rest up to the newline.
      } else if (pending_.size() + piece.size() > kPoseLineMaxChars + 1) {  // + 1: a '\r' before '\n'
        // Reject now rather than buffer without bound; the line counts once.
        ++line_number_;
        ++counters_.lines;
        ++counters_.rejected;
        counters_.last_error = name_ + " line " + std::to_string(line_number_) + ": line longer than the allowed " +
                               std::to_string(kPoseLineMaxChars) + " characters (the rest up to its newline skipped)";
        pending_.clear();
        skipping_long_line_ = true;
      } else {
        pending_.append(piece);
      }
      if (nl == std::string_view::npos) {
        break;
      }
      if (skipping_long_line_) {
        skipping_long_line_ = false;
      } else {
        takeLine(pending_, newest);
        pending_.clear();
      }
      data.remove_prefix(nl + 1);
    }
  }
  if (closed_ && !pending_.empty()) {
    takeLine(pending_, newest);  // a final line without its newline
    pending_.clear();
  }
  return newest;
}

// ---------------------------------------------------------------------------------------------

std::unique_ptr<PoseInput> openPoseInput(const std::string& url) {
  if (url == "stdin" || url == "-") {
    return std::make_unique<FdPoseInput>(STDIN_FILENO, "stdin", false);
  }
  const auto colon = url.find(':');
  const std::string scheme = url.substr(0, colon);
  const std::string rest = colon == std::string::npos ? std::string() : url.substr(colon + 1);
  const std::string where = "pose input '" + url + "'";
  if (scheme == "udp") {
    const auto last = rest.rfind(':');
    const std::string host = last == std::string::npos ? std::string("0.0.0.0") : rest.substr(0, last);
    const std::string port_text = last == std::string::npos ? rest : rest.substr(last + 1);
    if (host.empty()) {
      throw LinkError(where + ": empty host; expected udp:PORT or udp:HOST:PORT (e.g. udp:127.0.0.1:5600)");
    }
    unsigned long port = 0;
    const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
    if (port_text.empty() || ec != std::errc{} || end != port_text.data() + port_text.size() || port > 65535) {
      throw LinkError(where + ": port '" + port_text +
                      "' must be an integer in [0, 65535] (0: any free port); expected udp:PORT or udp:HOST:PORT");
    }
    return std::make_unique<UdpPoseInput>(host, static_cast<std::uint16_t>(port), url);
  }
  if (scheme == "fd") {
    int fd = -1;
    const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), fd);
    if (rest.empty() || ec != std::errc{} || end != rest.data() + rest.size() || fd < 0) {
      throw LinkError(where + ": descriptor '" + rest + "' must be an integer in [0, " +
                      std::to_string(std::numeric_limits<int>::max()) + "]; expected fd:N (e.g. fd:3)");
    }
    return std::make_unique<FdPoseInput>(fd, "fd:" + std::to_string(fd), false);
  }
  throw LinkError(where + ": unknown scheme '" + scheme + "', expected one of " + kPoseForms);
}

}  // namespace pushgrasp::link
