// Object pose input: measurements of the pushed object's pose (motion capture → host) for the
// host's optional object feedback, read without blocking from UDP, stdin or a file descriptor.
//
// Format (one pose per text line; see host/link/README.md, "Object pose input"):
//
//   x y theta [age_ms]
//
//   x, y      metres, in the plan's world frame (the frame of the scenario's trajectory),
//             |x|, |y| ≤ 100
//   theta     radians in the same frame, |theta| ≤ 100 (not wrapped: any branch is accepted)
//   age_ms    optional, milliseconds, 0 ≤ age_ms ≤ 10000: how old the measurement already was
//             when it was sent (capture + processing latency); 0 when absent
//
// Fields are separated by any run of spaces and tabs, or by one comma with optional spaces or
// tabs around it ("1.0, 2.0, 0.5"; two commas in a row are an empty field and rejected; commas in
// some gaps but not in others are rejected, so "1,5 2 3" is not read as four fields). Numbers
// are decimal floating point as std::from_chars reads them (locale independent: '.' is the
// decimal point; exponents allowed; an optional leading '+'); nan and inf are rejected. Blank
// lines and lines whose first non-blank character is '#' are ignored. A trailing '\r' is
// dropped (CRLF senders). A line longer than 256 characters is rejected.
//
// Streams (stdin, fd:N): newline-terminated lines; a partial line is kept until its newline
// arrives; a final unterminated line is taken at end of input. UDP: one line per datagram (the
// trailing newline optional), or several newline-separated lines per datagram, newest last.
//
// Not thread-safe: one thread polls an input.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/link/transport.hpp"

namespace pushgrasp::link {

/// Limits of the line format (see the file comment).
inline constexpr std::size_t kPoseLineMaxChars = 256;
inline constexpr double kPoseMaxAbsPosition_m = 100.0;
inline constexpr double kPoseMaxAbsTheta_rad = 100.0;
inline constexpr double kPoseMaxAge_ms = 10000.0;

/// One measurement of the object's pose in the plan's world frame.
struct PoseFix {
  double x = 0.0, y = 0.0;  ///< m
  double theta = 0.0;       ///< rad
  double age_s = 0.0;       ///< how old the measurement already was when sent (capture latency), ≥ 0
};

/// Parses one line of the documented format (without its '\n'). Returns nullopt for a
/// blank/comment line (error left empty) or for a malformed line (error set to a message that
/// says what is wrong and what is allowed, e.g. "expected 3 or 4 numbers: x y theta [age_ms],
/// got 2"). On success `error` is cleared. O(line length); never throws for any input.
std::optional<PoseFix> parsePoseLine(std::string_view line, std::string& error);

struct PoseInputCounters {
  std::uint64_t lines = 0;     ///< lines / datagrams read (not counting blank and comments)
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;  ///< malformed
  std::string last_error;      ///< "<source> line N: <what>" of the latest rejected one
};

/// A non-blocking source of object poses.
class PoseInput {
 public:
  virtual ~PoseInput() = default;
  /// Reads everything available now without blocking; returns the newest valid pose read in
  /// this call (nullopt: none). Malformed input is counted, never thrown. Throws LinkError only
  /// for an operating-system error on the descriptor itself (e.g. EBADF, EIO), never for what
  /// it carries.
  virtual std::optional<PoseFix> poll() = 0;
  virtual bool closed() const = 0;           ///< end of input (stdin EOF); UDP never closes
  virtual std::string describe() const = 0;  ///< e.g. "udp:127.0.0.1:5600", "stdin"
  const PoseInputCounters& counters() const { return counters_; }

 protected:
  PoseInputCounters counters_;
};

/// UDP datagrams on an AF_INET socket (SOCK_DGRAM, non-blocking, close-on-exec). Each poll()
/// drains the socket queue with recvfrom until EAGAIN (at most kMaxDatagramsPerPoll per call,
/// so a flooding sender cannot stall the caller; the rest is read by the next call).
/// Error messages name the datagram's sequence number and its sender:
/// "udp:127.0.0.1:5600 datagram 7 from 127.0.0.1:40312 line 1: <what>".
class UdpPoseInput final : public PoseInput {
 public:
  static constexpr std::size_t kMaxDatagramsPerPoll = 4096;

  /// Binds `host` (a numeric IPv4 address or a name resolving to one; "0.0.0.0": every
  /// interface) at `port` (0: an ephemeral port, see port()). Throws LinkError naming `url`
  /// (used in messages only) and the errno text when the socket cannot be bound.
  UdpPoseInput(const std::string& host, std::uint16_t port, const std::string& url);
  ~UdpPoseInput() override;
  UdpPoseInput(const UdpPoseInput&) = delete;
  UdpPoseInput& operator=(const UdpPoseInput&) = delete;

  std::optional<PoseFix> poll() override;
  bool closed() const override { return false; }
  /// "udp:ADDR:PORT" with the address and port actually bound (the real port for port 0).
  std::string describe() const override;
  /// The port actually bound (getsockname), also when opened with port 0.
  std::uint16_t port() const { return port_; }
  /// The socket, e.g. to wait for input with poll(2) (still owned by this object).
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  std::string address_;
  std::uint16_t port_ = 0;
  std::uint64_t datagrams_ = 0;
  std::vector<char> buffer_;
};

/// Newline-terminated text lines from a file descriptor (stdin, a pipe, a FIFO, a file). The
/// descriptor's flags are never changed: each poll() checks it with poll(2) and a zero timeout
/// before every read(2), so a blocking stdin stays blocking for everyone else. Reads at most
/// kMaxBytesPerPoll per call. Error messages: "stdin line 12: <what>" (every line counts,
/// blank and comment lines too).
class FdPoseInput final : public PoseInput {
 public:
  static constexpr std::size_t kMaxBytesPerPoll = 1 << 20;

  /// Reads `fd`, named `name` in messages ("stdin", "fd:3"); closes it on destruction only if
  /// `owns_fd`. Throws LinkError if `fd` is not an open descriptor.
  FdPoseInput(int fd, std::string name, bool owns_fd);
  ~FdPoseInput() override;
  FdPoseInput(const FdPoseInput&) = delete;
  FdPoseInput& operator=(const FdPoseInput&) = delete;

  std::optional<PoseFix> poll() override;
  bool closed() const override { return closed_; }
  std::string describe() const override { return name_; }

 private:
  void takeLine(std::string_view line, std::optional<PoseFix>& newest);

  int fd_;
  std::string name_;
  bool owns_fd_;
  bool closed_ = false;
  bool skipping_long_line_ = false;  ///< inside a line already rejected as too long
  std::uint64_t line_number_ = 0;
  std::string pending_;              ///< the partial line read so far
};

/// Opens a pose input:
///   "udp:PORT"       binds 0.0.0.0:PORT (every interface), PORT in [0, 65535], 0 = ephemeral
///   "udp:HOST:PORT"  binds HOST (e.g. 127.0.0.1) — the returned object is a UdpPoseInput,
///                    whose describe() and port() show the port actually bound
///   "stdin" or "-"   standard input (not closed by the input)
///   "fd:N"           an already open file descriptor N ≥ 0, e.g. a pipe (not closed by the input)
/// Throws LinkError with a message that names the URL and says what to fix (bad port range,
/// cannot resolve or bind: errno text, fd not open, unknown scheme listing the allowed ones).
std::unique_ptr<PoseInput> openPoseInput(const std::string& url);

}  // namespace pushgrasp::link
