// pushgrasp drive PLAN --link URL [--nodes 1,2,3]: streams a plan's differential-drive
// references to robots and supervises the run (sim::superviseMission, the code the demo runs
// against emulated robots): handshake, parameters, start poses, synchronised start, streaming,
// end of run; live status on a terminal; Ctrl-C or any robot's fault e-stops the whole team.
// URL: can:IFACE, slcan:TTY@BITRATE, serial:TTY@BAUD, tcp:HOST:PORT, or sim (emulated robots
// in this process, placed at the plan's start poses, in simulated time).
// --object-pose SOURCE: object feedback (sim::ObjectFeedback) from motion capture
// (udp:PORT, udp:HOST:PORT, stdin, fd:N; format in host/link/README.md) or, with --link sim,
// from the emulator's world (sim).
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "plan_json.hpp"
#include "pushgrasp/link/fleet.hpp"
#include "pushgrasp/link/pose_input.hpp"
#include "pushgrasp/link/transport.hpp"
#include "pushgrasp/sim/emulated_mission.hpp"

namespace pushgrasp::cli {
namespace {

struct DriveOptions {
  std::string plan;
  std::string link;
  std::vector<int> nodes;
  std::string log;
  bool fd = false;
  bool quiet = false;
  std::string object_pose;
  double feedback_integral = sim::ObjectFeedbackOptions{}.position_integral;
};

std::string statusLine(const link::Fleet& fleet, std::uint64_t start_us) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  const std::uint64_t now = fleet.now();
  s.precision(1);
  s << "t=" << (start_us != 0 && now >= start_us ? static_cast<double>(now - start_us) * 1e-6 : 0.0) << "s";
  for (const std::uint8_t n : fleet.nodes()) {
    const auto& r = fleet.robot(n);
    s << " | " << static_cast<int>(n) << ":" << link::toString(r.phase);
    if (r.last_status) {
      s.precision(1);
      s << " #" << r.last_status->executing_index << " err "
        << static_cast<double>(r.last_status->tracking_error_m_q16) / 65.536 << "mm";
    }
  }
  return s.str();
}

int runDrive(const DriveOptions& o) {
  const planner::Plan plan = readPlan(o.plan);
  std::vector<std::uint8_t> nodes;
  for (const int n : o.nodes) {
    if (n < 1 || n > 127) throw UserError("--nodes: " + std::to_string(n) + " is outside [1, 127]");
    nodes.push_back(static_cast<std::uint8_t>(n));
  }
  sim::Mission mission;
  try {
    mission = sim::missionFromPlan(plan, nodes);
  } catch (const std::invalid_argument& e) {
    throw UserError(o.plan + ": " + e.what());
  }

  // The transport: real links, or emulated robots on an in-process bus.
  std::unique_ptr<sim::Emulator> emulator;
  std::unique_ptr<link::Transport> transport;
  link::Fleet::Clock clock = link::Fleet::steadyClock();
  try {
    if (o.link == "sim" || o.link.rfind("sim:", 0) == 0) {
      sim::EmulatedMissionOptions eo;
      eo.emulator.bus_name = o.link == "sim" ? "default" : o.link.substr(4);
      emulator = std::make_unique<sim::Emulator>(sim::emulatorForPlan(plan, mission, eo));
      clock = emulator->clock();
    }
    transport = link::openTransport(o.link);
  } catch (const link::LinkError& e) {
    throw UserError(std::string("--link: ") + e.what());
  }
  std::unique_ptr<link::TrafficLog> log;
  if (!o.log.empty()) {
    try {
      log = std::make_unique<link::TrafficLog>(o.log);
    } catch (const std::exception& e) {
      throw UserError(std::string("--log: ") + e.what());
    }
  }
  link::ChannelOptions channel;
  channel.log = log.get();
  channel.use_can_fd = o.fd;
  // Object feedback: the emulator's world, or a motion-capture input.
  std::optional<sim::ObjectFeedback> feedback;
  std::unique_ptr<link::PoseInput> pose_input;
  link::FleetConfig fleet_config;
  if (!o.object_pose.empty()) {
    if (o.object_pose == "sim" && !emulator)
      throw UserError("--object-pose sim: needs --link sim (the emulator's world); real robots need motion capture "
                      "(udp:PORT, udp:HOST:PORT, stdin or fd:N)");
    if (o.object_pose != "sim") {
      try {
        pose_input = link::openPoseInput(o.object_pose);
      } catch (const link::LinkError& e) {
        throw UserError(std::string("--object-pose: ") + e.what());
      }
    }
    sim::ObjectFeedbackOptions fo;
    fo.position_integral = fo.angle_integral = o.feedback_integral;
    try {
      feedback.emplace(plan, mission, fo);
    } catch (const std::invalid_argument& e) {
      throw UserError(o.plan + ": " + e.what());
    }
    fleet_config.max_ahead_points = sim::requiredAheadPoints(mission);
  }
  link::Fleet fleet(*transport, fleet_config, clock, channel);
  const auto referenceTime = [&fleet](double age_s) {
    return (static_cast<double>(fleet.now()) - static_cast<double>(fleet.startTimeUs())) * 1e-6 - age_s;
  };

  link::installInterruptHandler();
  const bool tty = !o.quiet && isatty(STDOUT_FILENO) != 0;
  sim::SuperviseOptions so;
  // The emulator's world as the object's pose sensor: 50 Hz, exact, no latency.
  std::optional<sim::EmulatedPoseSensor> world_poses;
  if (feedback && o.object_pose == "sim") world_poses.emplace(sim::PoseSensorOptions{50.0, 0.0, 0.0, 0.0, 1, -1.0});
  if (emulator) {
    sim::Emulator* emu = emulator.get();
    so.idle = [&, emu] {
      emu->step();
      if (world_poses) world_poses->step(*emu, fleet.startTimeUs(), *feedback);
    };
  } else {
    so.idle = [] { std::this_thread::sleep_for(std::chrono::microseconds(500)); };
  }
  so.interrupted = [] { return link::interruptRequested(); };
  auto last_print = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  bool pose_input_closed = false;
  so.on_round = [&](const link::Fleet& f) {
    if (pose_input && !pose_input_closed) {
      try {
        const std::optional<link::PoseFix> fix = pose_input->poll();
        if (fix && f.startTimeUs() != 0)
          feedback->observe(referenceTime(fix->age_s), {fix->x, fix->y, fix->theta}, fix->age_s);
        if (pose_input->closed()) {
          pose_input_closed = true;
          if (!o.quiet)
            std::fprintf(stderr, "pushgrasp: drive: %s: end of input (object feedback holds its correction)\n",
                         pose_input->describe().c_str());
        }
      } catch (const link::LinkError& e) {  // the pose source broke: stop reading, keep the robots going
        pose_input_closed = true;
        std::fprintf(stderr, "pushgrasp: drive: %s: %s (object feedback holds its correction)\n",
                     pose_input->describe().c_str(), e.what());
      }
    }
    if (!tty) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_print < std::chrono::milliseconds(200)) return;
    last_print = now;
    std::printf("\r\033[K%s", statusLine(f, f.startTimeUs()).c_str());
    std::fflush(stdout);
  };
  if (feedback) so.object_feedback = &*feedback;
  sim::MissionOutcome out;
  try {
    out = sim::superviseMission(fleet, mission, so);
  } catch (const link::LinkError& e) {
    if (tty) std::printf("\n");
    std::fprintf(stderr, "pushgrasp: drive: link lost: %s\n", e.what());
    return kExitNegativeOutcome;
  }
  if (tty) std::printf("\n");
  if (!o.quiet) {
    for (const auto& e : out.events) std::printf("event   %s\n", e.c_str());
    for (const auto& r : out.robots)
      std::printf("robot %-3u %s, last %s/%s, tracking (own estimate) max %.4f m mean %.4f m, faults 0x%x\n",
                  static_cast<unsigned>(r.node), r.phase.c_str(), r.last_state.c_str(), r.last_stop_reason.c_str(),
                  r.max_tracking_error, r.mean_tracking_error, static_cast<unsigned>(r.fault_flags));
    if (feedback) {
      const auto& f = feedback->summary();
      std::printf("feedback %s: %llu poses, %llu used, %llu rejected, %llu lost; correction max %.4f m / %.4f rad\n",
                  pose_input ? pose_input->describe().c_str() : "sim", static_cast<unsigned long long>(f.poses),
                  static_cast<unsigned long long>(f.used), static_cast<unsigned long long>(f.rejected),
                  static_cast<unsigned long long>(f.losses), f.max_offset, f.max_angle);
    }
    if (pose_input && pose_input->counters().rejected > 0)
      std::printf("feedback %llu malformed pose lines, last: %s\n",
                  static_cast<unsigned long long>(pose_input->counters().rejected),
                  pose_input->counters().last_error.c_str());
  }
  if (out.completed) {
    if (!o.quiet) std::printf("drive   completed: every robot executed its reference\n");
    return 0;
  }
  std::printf("drive   SAFE STOP%s: %s; %s\n", out.interrupted ? " (operator)" : "", out.failure.c_str(),
              out.all_stopped ? "every robot acknowledged the stop" : "NOT every robot acknowledged the stop");
  std::printf("%s", out.report.c_str());
  return kExitNegativeOutcome;
}

}  // namespace

void addDriveCommand(CLI::App& app, int& status) {
  auto opts = std::make_shared<DriveOptions>();
  CLI::App* cmd = app.add_subcommand(
      "drive", "Stream a plan to robots (can:, slcan:, serial:, tcp:, sim) and supervise the run; Ctrl-C e-stops");
  cmd->add_option("plan", opts->plan, "Plan file (JSON, differential_drive references)")->required();
  cmd->add_option("--link,-l", opts->link, "Transport URL: can:IFACE | slcan:TTY@BITRATE | serial:TTY@BAUD | tcp:HOST:PORT | sim")
      ->required();
  cmd->add_option("--nodes", opts->nodes, "Node ids of the plan's robots, in order (default 1,2,...)")->delimiter(',');
  cmd->add_option("--log", opts->log, "candump-format log of the CAN traffic");
  cmd->add_flag("--fd", opts->fd, "Send CAN FD frames (CAN transports that support them)");
  cmd->add_option("--object-pose", opts->object_pose,
                  "Object feedback from the object's pose: udp:PORT | udp:HOST:PORT | stdin | fd:N (lines 'x y theta "
                  "[age_ms]'), or sim (the emulator's world, with --link sim)");
  cmd->add_option("--feedback-integral", opts->feedback_integral, "Object feedback: integral gain K_i [1/s]")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", opts->quiet, "Only print the outcome of a failed run");
  cmd->callback([opts, &status] { status = runDrive(*opts); });
}

}  // namespace pushgrasp::cli
