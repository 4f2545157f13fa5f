// Object pose input: the line parser, and the inputs against real OS objects — UDP datagrams
// over loopback from a real sendto socket, a pipe(2) as fd:N and as stdin.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "pushgrasp/link/pose_input.hpp"

using namespace pushgrasp::link;

namespace {

struct Pipe {
  int r = -1;
  int w = -1;
  Pipe() {
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    r = fds[0];
    w = fds[1];
  }
  ~Pipe() {
    closeWrite();
    if (r >= 0) {
      ::close(r);
    }
  }
  void write(const std::string& text) const {
    REQUIRE(::write(w, text.data(), text.size()) == static_cast<ssize_t>(text.size()));
  }
  void closeWrite() {
    if (w >= 0) {
      ::close(w);
      w = -1;
    }
  }
};

struct UdpSender {
  int fd = -1;
  UdpSender() {
    fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    REQUIRE(fd >= 0);
  }
  ~UdpSender() { ::close(fd); }
  void send(std::uint16_t port, const std::string& payload) const {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(::sendto(fd, payload.data(), payload.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
            static_cast<ssize_t>(payload.size()));
  }
  std::uint16_t localPort() const {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    REQUIRE(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0);
    return ntohs(a.sin_port);
  }
};

// Polls until `lines` lines were read (loopback delivery is practically immediate, but the
// kernel does not promise it); returns the newest pose seen over all the calls.
std::optional<PoseFix> pollUntilLines(PoseInput& input, std::uint64_t lines) {
  std::optional<PoseFix> newest;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (input.counters().lines < lines && std::chrono::steady_clock::now() < deadline) {
    if (auto* udp = dynamic_cast<UdpPoseInput*>(&input)) {
      pollfd p{udp->fd(), POLLIN, 0};
      ::poll(&p, 1, 10);
    }
    if (auto fix = input.poll()) {
      newest = fix;
    }
  }
  REQUIRE(input.counters().lines == lines);
  return newest;
}

std::string messageOf(const std::string& url) {
  try {
    (void)openPoseInput(url);
  } catch (const LinkError& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST_CASE("parsePoseLine accepts the documented forms") {
  struct Case {
    const char* line;
    double x, y, theta, age_s;
  };
  const Case cases[] = {
      {"1 2 3", 1.0, 2.0, 3.0, 0.0},
      {"0.5 -0.25 1.5707963267948966", 0.5, -0.25, 1.5707963267948966, 0.0},
      {"1,2,3", 1.0, 2.0, 3.0, 0.0},
      {"1, 2, 3, 40", 1.0, 2.0, 3.0, 0.040},
      {"1 ,2 , 3", 1.0, 2.0, 3.0, 0.0},
      {"\t1\t2\t3\t250\t", 1.0, 2.0, 3.0, 0.25},
      {"  1e-3   -2E1 +0.5  0", 0.001, -20.0, 0.5, 0.0},
      {"1 2 3 12.5\r", 1.0, 2.0, 3.0, 0.0125},
      {".5 -.5 -0 10000", 0.5, -0.5, 0.0, 10.0},
      {"100 -100 -100", 100.0, -100.0, -100.0, 0.0},
      {"-7.25 3.125 6.5 0.001", -7.25, 3.125, 6.5, 1e-6},
  };
  for (const Case& c : cases) {
    INFO("line: '" << c.line << "'");
    std::string error = "stale";
    const auto fix = parsePoseLine(c.line, error);
    REQUIRE(fix);
    CHECK(error.empty());
    CHECK(fix->x == c.x);
    CHECK(fix->y == c.y);
    CHECK(fix->theta == c.theta);
    CHECK(fix->age_s == Approx(c.age_s).margin(1e-15));
  }
}

TEST_CASE("parsePoseLine ignores blank and comment lines without an error") {
  for (const char* line : {"", "   ", "\t \t", "\r", "# x y theta", "   # indented comment", "#1 2 3"}) {
    INFO("line: '" << line << "'");
    std::string error = "stale";
    CHECK_FALSE(parsePoseLine(line, error));
    CHECK(error.empty());
  }
}

TEST_CASE("parsePoseLine rejects malformed lines saying what is wrong and what is allowed") {
  struct Case {
    std::string line;
    const char* message;  // a part of the expected error
  };
  const std::vector<Case> cases = {
      {"1 2", "expected 3 or 4 numbers: x y theta [age_ms], got 2"},
      {"1", "got 1"},
      {"1 2 3 4 5", "expected 3 or 4 numbers: x y theta [age_ms], got 5"},
      {"hello world", "got 2"},
      {"1 2 abc", "field 3 (theta) 'abc' is not a number"},
      {"1 2 3 x", "field 4 (age_ms) 'x' is not a number"},
      {"1,5 2 3", "mixed separators: 1 of the 3 gaps between fields hold a comma"},  // a decimal comma
      {"1,5 2,5 3,5", "mixed separators: 3 of the 5 gaps"},
      {"1, 2 3", "use commas between all fields or none"},
      {"1.5.2 0 0", "field 1 (x) '1.5.2' is not a number"},
      {"0x10 0 0", "field 1 (x) '0x10' is not a number"},
      {"1m 2 3", "field 1 (x) '1m' is not a number"},
      {"1 2 3 # pose", "got 5"},  // no trailing comments
      {"+-1 0 0", "field 1 (x) '+-1' is not a number"},
      {"- 0 0", "field 1 (x) '-' is not a number"},
      {"nan 0 0", "field 1 (x) 'nan' is not finite"},
      {"0 NaN 0", "field 2 (y) 'NaN' is not finite"},
      {"0 0 inf", "field 3 (theta) 'inf' is not finite"},
      {"0 0 0 -infinity", "field 4 (age_ms) '-infinity' is not finite"},
      {"1e999 0 0", "field 1 (x) '1e999' is out of the range of a double"},
      {"100.5 0 0", "field 1 (x) = 100.5 m is outside the allowed range [-100, 100] m"},
      {"0 -150 0", "field 2 (y) = -150 m is outside the allowed range [-100, 100] m"},
      {"0 0 100.01", "field 3 (theta) = 100.01 rad is outside the allowed range [-100, 100] rad"},
      {"0 0 0 -1", "field 4 (age_ms) = -1 ms is outside the allowed range [0, 10000] ms"},
      {"0 0 0 10000.5", "field 4 (age_ms) = 10000.5 ms is outside the allowed range [0, 10000] ms"},
      {"1,,2,3", "empty field 2"},
      {",1,2,3", "empty field 1"},
      {"1,2,3,", "empty field 4"},
      {std::string("1 2\0 3", 6), "field 2 (y) '2\\x00' is not a number"},
      {std::string(300, '1'), "line of 300 characters is longer than the allowed 256"},
      {"# " + std::string(300, 'c'), "longer than the allowed 256"},
  };
  for (const Case& c : cases) {
    INFO("line: '" << c.line << "'");
    std::string error;
    CHECK_FALSE(parsePoseLine(c.line, error));
    CHECK_THAT(error, Catch::Contains(c.message));
  }
}

TEST_CASE("parsePoseLine: a 256-character line is accepted, 257 rejected") {
  std::string line = "1 2 3";
  line += std::string(kPoseLineMaxChars - line.size(), ' ');
  REQUIRE(line.size() == 256);
  std::string error;
  CHECK(parsePoseLine(line, error));
  CHECK(parsePoseLine(line + "\r", error));  // the '\r' of CRLF does not count
  CHECK_FALSE(parsePoseLine(line + " ", error));
  CHECK_THAT(error, Catch::Contains("257"));
}

TEST_CASE("UDP loopback: datagrams from a real socket, newest wins, malformed ones counted") {
  auto input = openPoseInput("udp:127.0.0.1:0");
  auto* udp = dynamic_cast<UdpPoseInput*>(input.get());
  REQUIRE(udp != nullptr);
  const std::uint16_t port = udp->port();
  REQUIRE(port != 0);
  CHECK(input->describe() == "udp:127.0.0.1:" + std::to_string(port));
  CHECK_FALSE(input->closed());
  CHECK_FALSE(input->poll());  // nothing sent yet: returns at once

  UdpSender sender;
  sender.send(port, "0.10 0.20 0.30\n");
  sender.send(port, "0.11,0.21,0.31,15");  // no trailing newline
  sender.send(port, "0.12\t0.22\t0.32\t20\n");
  const auto newest = pollUntilLines(*input, 3);
  REQUIRE(newest);
  CHECK(newest->x == 0.12);
  CHECK(newest->y == 0.22);
  CHECK(newest->theta == 0.32);
  CHECK(newest->age_s == Approx(0.020));
  CHECK(input->counters().accepted == 3);
  CHECK(input->counters().rejected == 0);
  CHECK_FALSE(input->poll());  // drained

  // One datagram with several lines: all taken, the last one is the newest.
  sender.send(port, "# batch\n1 1 1\n\n2 2 2 5\n3 3 3 7\n");
  const auto batch = pollUntilLines(*input, 6);
  REQUIRE(batch);
  CHECK(batch->x == 3.0);
  CHECK(batch->age_s == Approx(0.007));
  CHECK(input->counters().accepted == 6);

  // A malformed datagram: counted, named (its sequence number and sender), never thrown.
  sender.send(port, "0.5 0.5\n");
  CHECK_FALSE(pollUntilLines(*input, 7));
  CHECK(input->counters().rejected == 1);
  CHECK(input->counters().accepted == 6);
  const std::string expected_source =
      "udp:127.0.0.1:" + std::to_string(port) + " datagram 5 from 127.0.0.1:" + std::to_string(sender.localPort());
  CHECK(input->counters().last_error ==
        expected_source + " line 1: expected 3 or 4 numbers: x y theta [age_ms], got 2");

  // A bad line inside a batch: the good ones still count, the message names line 2.
  sender.send(port, "4 4 4\nnan 0 0\n");
  const auto after = pollUntilLines(*input, 9);
  REQUIRE(after);
  CHECK(after->x == 4.0);
  CHECK_THAT(input->counters().last_error, Catch::Contains("datagram 6 from") && Catch::Contains("line 2: field 1 (x) 'nan' is not finite"));
  CHECK(input->counters().rejected == 2);

  // An empty datagram is a blank line: nothing counted.
  sender.send(port, "");
  sender.send(port, "5 5 5");
  CHECK(pollUntilLines(*input, 10)->x == 5.0);
}

TEST_CASE("UDP: udp:PORT binds every interface") {
  auto input = openPoseInput("udp:0");
  const auto* udp = dynamic_cast<const UdpPoseInput*>(input.get());
  REQUIRE(udp != nullptr);
  CHECK(input->describe() == "udp:0.0.0.0:" + std::to_string(udp->port()));
  UdpSender sender;
  sender.send(udp->port(), "1 2 3");  // to 127.0.0.1
  CHECK(pollUntilLines(*input, 1)->theta == 3.0);
}

TEST_CASE("fd input over a real pipe: partial lines assembled, line numbers, EOF closes") {
  Pipe pipe;
  const int flags_before = ::fcntl(pipe.r, F_GETFL);
  auto input = openPoseInput("fd:" + std::to_string(pipe.r));
  CHECK(input->describe() == "fd:" + std::to_string(pipe.r));
  CHECK_FALSE(input->poll());
  CHECK_FALSE(input->closed());

  pipe.write("1.5 2");  // half a line
  CHECK_FALSE(input->poll());
  CHECK(input->counters().lines == 0);
  pipe.write("  0.25 30\n");
  const auto fix = input->poll();
  REQUIRE(fix);
  CHECK(fix->x == 1.5);
  CHECK(fix->y == 2.0);
  CHECK(fix->theta == 0.25);
  CHECK(fix->age_s == Approx(0.030));

  // Several lines in one write: one poll returns the newest; line numbers count every line.
  pipe.write("# header\n\n1 1 1\n2 2 2\n3 3\n");  // lines 2..6
  const auto newest_valid = input->poll();            // the malformed last line does not hide line 5
  REQUIRE(newest_valid);
  CHECK(newest_valid->x == 2.0);
  pipe.write("4 4 4\n");  // line 7
  const auto next = input->poll();
  REQUIRE(next);
  CHECK(next->x == 4.0);
  CHECK(input->counters().lines == 5);
  CHECK(input->counters().accepted == 4);
  CHECK(input->counters().rejected == 1);
  CHECK(input->counters().last_error ==
        "fd:" + std::to_string(pipe.r) + " line 6: expected 3 or 4 numbers: x y theta [age_ms], got 2");

  // A line too long is rejected once (even split over writes), the next one is read.
  pipe.write(std::string(200, '7'));
  CHECK_FALSE(input->poll());
  pipe.write(std::string(200, '8'));
  CHECK_FALSE(input->poll());
  CHECK(input->counters().rejected == 2);
  CHECK_THAT(input->counters().last_error, Catch::Contains("line 8: line longer than the allowed 256"));
  pipe.write(std::string(5000, '9') + "\n5 5 5\n");  // still line 8, then line 9
  const auto after_long = input->poll();
  REQUIRE(after_long);
  CHECK(after_long->x == 5.0);
  CHECK(input->counters().rejected == 2);
  CHECK(input->counters().lines == 7);

  // A write larger than one read(2) chunk (4096 bytes) is read whole by one poll.
  std::string many;
  for (int i = 0; i < 2000; ++i) {
    many += std::to_string(i % 100) + " 0 0\n";
  }
  pipe.write(many);
  CHECK(input->poll()->x == 99.0);
  CHECK(input->counters().accepted == 2005);

  // A final line without a newline is taken at EOF; then closed.
  pipe.write("6 6 6");
  CHECK_FALSE(input->poll());
  pipe.closeWrite();
  const auto last = input->poll();
  REQUIRE(last);
  CHECK(last->x == 6.0);
  CHECK(input->closed());
  CHECK_FALSE(input->poll());
  CHECK(::fcntl(pipe.r, F_GETFL) == flags_before);  // still blocking: flags untouched
  input.reset();
  CHECK(::fcntl(pipe.r, F_GETFL) >= 0);  // fd:N is not closed by the input
}

TEST_CASE("stdin input reads fd 0 without changing its flags and does not close it") {
  Pipe pipe;
  const int saved = ::dup(STDIN_FILENO);
  REQUIRE(saved >= 0);
  REQUIRE(::dup2(pipe.r, STDIN_FILENO) == STDIN_FILENO);
  const int flags_before = ::fcntl(STDIN_FILENO, F_GETFL);
  REQUIRE((flags_before & O_NONBLOCK) == 0);
  {
    auto input = openPoseInput("-");
    CHECK(input->describe() == "stdin");
    CHECK(openPoseInput("stdin")->describe() == "stdin");
    CHECK_FALSE(input->poll());
    pipe.write("0.5 0.5 0.5\nbad\n");
    const auto fix = input->poll();
    REQUIRE(fix);
    CHECK(fix->x == 0.5);
    CHECK(input->counters().last_error == "stdin line 2: expected 3 or 4 numbers: x y theta [age_ms], got 1");
    pipe.closeWrite();
    CHECK_FALSE(input->poll());
    CHECK(input->closed());
    CHECK(::fcntl(STDIN_FILENO, F_GETFL) == flags_before);
  }
  CHECK(::fcntl(STDIN_FILENO, F_GETFL) >= 0);  // still open
  REQUIRE(::dup2(saved, STDIN_FILENO) == STDIN_FILENO);
  ::close(saved);
}

TEST_CASE("openPoseInput errors name the URL and say what to fix") {
  CHECK_THAT(messageOf("tcp:5600"), Catch::Contains("pose input 'tcp:5600': unknown scheme 'tcp'") &&
                                        Catch::Contains("udp:PORT, udp:HOST:PORT, stdin (or -), fd:N"));
  CHECK_THAT(messageOf(""), Catch::Contains("unknown scheme ''"));
  CHECK_THAT(messageOf("udp:70000"),
             Catch::Contains("pose input 'udp:70000': port '70000' must be an integer in [0, 65535]"));
  CHECK_THAT(messageOf("udp:127.0.0.1:70000"), Catch::Contains("'udp:127.0.0.1:70000'") && Catch::Contains("[0, 65535]"));
  CHECK_THAT(messageOf("udp:"), Catch::Contains("port '' must be an integer"));
  CHECK_THAT(messageOf("udp:-1"), Catch::Contains("port '-1' must be an integer"));
  CHECK_THAT(messageOf("udp:127.0.0.1:56x"), Catch::Contains("port '56x'"));
  CHECK_THAT(messageOf("udp::5600"), Catch::Contains("empty host"));
  CHECK_THAT(messageOf("fd:abc"), Catch::Contains("pose input 'fd:abc': descriptor 'abc' must be an integer"));
  CHECK_THAT(messageOf("fd:-3"), Catch::Contains("descriptor '-3'"));
  // A descriptor number that is surely not open (above any usual RLIMIT_NOFILE).
  CHECK_THAT(messageOf("fd:1000000"), Catch::Contains("pose input 'fd:1000000': descriptor 1000000 is not open: Bad file descriptor"));
  // 192.0.2.1 (TEST-NET-1, RFC 5737) is not an address of this machine.
  CHECK_THAT(messageOf("udp:192.0.2.1:0"), Catch::Contains("pose input 'udp:192.0.2.1:0': cannot bind 192.0.2.1:0: ") &&
                                               Catch::Contains("Cannot assign requested address"));
}

TEST_CASE("openPoseInput: a port already in use is reported with the URL and errno text") {
  auto first = openPoseInput("udp:127.0.0.1:0");
  const auto port = dynamic_cast<UdpPoseInput&>(*first).port();
  const std::string url = "udp:127.0.0.1:" + std::to_string(port);
  const std::string message = messageOf(url);
  CHECK_THAT(message, Catch::Contains("pose input '" + url + "': cannot bind 127.0.0.1:" + std::to_string(port) +
                                      ": Address already in use"));
  CHECK_THAT(message, Catch::Contains("choose another port"));
  // Every interface on the same port collides as well.
  CHECK_THAT(messageOf("udp:" + std::to_string(port)), Catch::Contains("Address already in use"));
}
