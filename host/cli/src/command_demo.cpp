// pushgrasp demo [--out DIR]: the method's case study end to end on emulated robots — plan the
// configuration (random candidates, filters, largest MHD, refinement), derive each robot's
// differential-drive reference (approach + push), run three emulated e-pucks, each with its
// own firmware core (LTV-MPC) behind a sim HAL, on an emulated CAN bus that a host Fleet
// streams the references over, and report success, E, δ, MHD, the object's deviation and each
// robot's tracking error. Writes plan.json, demo.json, trace.csv, bus.log (candump) and
// figures (sim/scripts/demo_figures.py) to DIR. Details: sim/EMULATOR.md.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "plan_json.hpp"
#include "pushgrasp/planner/planner.hpp"
#include "pushgrasp/sim/emulated_mission.hpp"
#include "pushgrasp/sim/planned_push.hpp"
#include "scenario_json.hpp"

#ifndef PUSHGRASP_SCENARIO_DIR
#define PUSHGRASP_SCENARIO_DIR "host/scenarios"
#endif
#ifndef PUSHGRASP_DEMO_FIGURES
#define PUSHGRASP_DEMO_FIGURES "sim/scripts/demo_figures.py"
#endif
#ifndef PUSHGRASP_PYTHON
#define PUSHGRASP_PYTHON "/usr/bin/python3"
#endif

namespace pushgrasp::cli {
namespace {

struct DemoOptions {
  std::string out = "demo";
  std::string scenario;
  std::size_t samples = 1000;
  std::uint64_t seed = 1;
  double loss = 0.0;
  double latency_ms = 0.0;
  double corruption = 0.0;
  int silent_node = 0;
  double silent_at = 5.0;
  double stall_force = 1.5;
  bool no_figures = false;
  double contact_friction = -1.0;
  bool json = false;
  bool object_feedback = false;
  double feedback_gain = sim::ObjectFeedbackOptions{}.position_gain;
  double feedback_integral = sim::ObjectFeedbackOptions{}.position_integral;
  double pose_rate = sim::PoseSensorOptions{}.rate_hz;
  double pose_latency_ms = sim::PoseSensorOptions{}.latency * 1000.0;
  double pose_noise_mm = sim::PoseSensorOptions{}.position_noise * 1000.0;
  double pose_fails_at = -1.0;
};

void writeTrace(const sim::EmulatedMissionResult& r, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw UserError(path + ": cannot write the trace");
  f << "t,object_x,object_y,object_theta,ref_x,ref_y,ref_theta";
  const std::size_t n = r.robots.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string p = "r" + std::to_string(r.robots[i].node) + "_";
    f << ',' << p << "x," << p << "y," << p << "theta," << p << "ref_x," << p << "ref_y," << p << "est_x," << p
      << "est_y," << p << "left_sps," << p << "right_sps," << p << "fx," << p << "fy," << p << "gap," << p << "state";
  }
  const bool corrected = !r.trace_correction.empty();
  if (corrected) f << ",corr_dx,corr_dy,corr_dtheta";
  f << '\n';
  char buf[64];
  const auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.6f", v);
    return std::string(buf);
  };
  for (std::size_t k = 0; k < r.trace.size(); ++k) {
    const auto& s = r.trace[k];
    const auto& o = r.object_reference[k];
    f << num(r.trace_time[k]) << ',' << num(s.object.x) << ',' << num(s.object.y) << ',' << num(s.object.theta) << ','
      << num(o.x) << ',' << num(o.y) << ',' << num(o.theta);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& a = s.robots[i];
      const auto& ref = r.robot_reference[k][i];
      f << ',' << num(a.pose.x) << ',' << num(a.pose.y) << ',' << num(a.pose.theta) << ',' << num(ref.x()) << ','
        << num(ref.y()) << ',' << num(a.estimate.x) << ',' << num(a.estimate.y) << ',' << a.left_steps_per_s << ','
        << a.right_steps_per_s << ',' << num(a.force.x()) << ',' << num(a.force.y()) << ',' << num(a.gap) << ','
        << a.state;
    }
    if (corrected) {
      const auto& c = r.trace_correction[k];
      f << ',' << num(c.dx) << ',' << num(c.dy) << ',' << num(c.dtheta);
    }
    f << '\n';
  }
}

nlohmann::json summaryJson(const planner::Plan& plan, const sim::EmulatedMissionResult& r, double plan_wall,
                           double run_wall) {
  nlohmann::json j;
  const auto& e = plan.selection.best_evaluation;
  j["success"] = r.success;
  j["completed"] = r.mission.completed;
  j["emergency_stopped"] = r.mission.emergency_stopped;
  j["failure"] = r.mission.failure;
  j["MHD"] = e.indices.MHD;
  j["compatible"] = e.compatibility.compatible;
  j["E"] = r.E;
  j["delta"] = r.delta;
  j["max_deviation"] = r.max_deviation;
  j["mean_deviation"] = r.mean_deviation;
  j["final_error"] = r.final_error;
  j["final_angle_error"] = r.final_angle_error;
  j["simulated_time"] = r.simulated_time;
  j["plan_wall_time"] = plan_wall;
  j["run_wall_time"] = run_wall;
  j["real_time_factor"] = run_wall > 0.0 ? r.simulated_time / run_wall : 0.0;
  j["push_start"] = plan.references.push_start;
  j["push_end"] = plan.references.push_end;
  j["frames_logged"] = r.frames_logged;
  j["bus"] = {{"sent", r.bus.sent}, {"delivered", r.bus.delivered}, {"lost", r.bus.lost}, {"corrupted", r.bus.corrupted}};
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& a : r.robots) {
    robots.push_back({{"node", a.node},
                      {"kept_contact", a.kept_contact},
                      {"contact_fraction", a.contact_fraction},
                      {"max_gap", a.max_gap},
                      {"mean_force", a.mean_force},
                      {"max_tracking_error", a.max_tracking_error},
                      {"rms_tracking_error", a.rms_tracking_error},
                      {"final_pose_error", a.final_pose_error},
                      {"skipped_steps", a.skipped_steps},
                      {"telemetry_max_tracking_error", a.telemetry.max_tracking_error},
                      {"telemetry_reports", a.telemetry.reports},
                      {"max_solve_time_us", a.telemetry.max_solve_time_us},
                      {"phase", a.telemetry.phase},
                      {"last_state", a.telemetry.last_state},
                      {"last_stop_reason", a.telemetry.last_stop_reason},
                      {"fault_flags", a.telemetry.fault_flags}});
  }
  j["robots"] = robots;
  nlohmann::json outline = nlohmann::json::array();
  for (const auto& v : sim::objectOutline(plan.scenario.object)) outline.push_back({v.x(), v.y()});
  j["object_outline"] = outline;
  nlohmann::json contacts = nlohmann::json::array();
  for (const auto& c : plan.selection.best.contacts)
    contacts.push_back({{"point", {c.point.x, c.point.y}}, {"agent_centre", {c.agent_centre.x, c.agent_centre.y}}});
  j["contacts"] = contacts;
  j["agent_radius"] = plan.scenario.agents.radius;
  j["events"] = r.mission.events;
  if (r.feedback) {
    const auto& f = *r.feedback;
    j["object_feedback"] = {{"poses", f.poses},
                            {"used", f.used},
                            {"rejected", f.rejected},
                            {"losses", f.losses},
                            {"points_rewritten", f.points_rewritten},
                            {"max_offset", f.max_offset},
                            {"max_angle", f.max_angle},
                            {"max_error", f.max_error}};
  }
  return j;
}

int runDemo(const DemoOptions& o) {
  const std::string scenario_path =
      o.scenario.empty() ? std::string(PUSHGRASP_SCENARIO_DIR) + "/demo.json" : o.scenario;
  planner::Scenario sc = readScenario(scenario_path);
  sc.agents.kind = planner::AgentKind::DifferentialDrive;  // e-pucks
  planner::SelectionOptions so;
  so.samples = o.samples;
  so.seed = o.seed;
  const auto t0 = std::chrono::steady_clock::now();
  planner::Plan plan;
  try {
    plan = planner::planScenario(sc, so, planner::ReferenceOptions{});
  } catch (const std::invalid_argument& e) {
    throw UserError(std::string("demo: plan: ") + e.what());
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (plan.selection.status != planner::PlannerStatus::Solved) {
    std::printf("demo: no configuration: %s\n", plan.selection.message.c_str());
    return kExitNegativeOutcome;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) throw UserError(o.out + ": cannot create the output directory (" + ec.message() + ")");
  writePlan(plan, o.out + "/plan.json");

  sim::EmulatedMissionOptions mo;
  mo.emulator.faults.loss = o.loss;
  mo.emulator.faults.corruption = o.corruption;
  mo.emulator.faults.latency_us = static_cast<std::uint64_t>(o.latency_ms * 1000.0);
  mo.emulator.bus_seed = o.seed;
  mo.stall_force = o.stall_force;
  if (o.contact_friction >= 0.0) mo.contact_friction = o.contact_friction;
  mo.log_path = o.out + "/bus.log";
  if (o.silent_node > 0) {
    if (static_cast<std::size_t>(o.silent_node) > plan.references.agents.size())
      throw UserError("--silent-node: " + std::to_string(o.silent_node) + " is not a robot of the plan (1.." +
                      std::to_string(plan.references.agents.size()) + ")");
    mo.silent_robot = static_cast<std::size_t>(o.silent_node - 1);
    mo.silence_at = o.silent_at;
  }
  if (o.object_feedback) {
    sim::ObjectFeedbackOptions fo;
    fo.position_gain = fo.angle_gain = o.feedback_gain;
    fo.position_integral = fo.angle_integral = o.feedback_integral;
    mo.object_feedback = fo;
    mo.pose_sensor.rate_hz = o.pose_rate;
    mo.pose_sensor.latency = o.pose_latency_ms / 1000.0;
    mo.pose_sensor.position_noise = o.pose_noise_mm / 1000.0;
    mo.pose_sensor.angle_noise = mo.pose_sensor.position_noise * 4.0;  // ≈ 0.5 mm over a 0.12 m marker spread
    mo.pose_sensor.seed = o.seed;
    mo.pose_sensor.fails_at = o.pose_fails_at;
  }
  const auto t2 = std::chrono::steady_clock::now();
  sim::EmulatedMissionResult r;
  try {
    r = sim::runEmulatedMission(plan, mo);
  } catch (const std::invalid_argument& e) {
    throw UserError(std::string("demo: ") + e.what());
  }
  const auto t3 = std::chrono::steady_clock::now();
  const double plan_wall = std::chrono::duration<double>(t1 - t0).count();
  const double run_wall = std::chrono::duration<double>(t3 - t2).count();

  writeTrace(r, o.out + "/trace.csv");
  const nlohmann::json summary = summaryJson(plan, r, plan_wall, run_wall);
  {
    std::ofstream f(o.out + "/demo.json");
    if (!f) throw UserError(o.out + "/demo.json: cannot write");
    f << summary.dump(2) << '\n';
  }
  bool figures = false;
  if (!o.no_figures) {
    const std::string cmd = std::string(PUSHGRASP_PYTHON) + " " + PUSHGRASP_DEMO_FIGURES + " '" + o.out + "' >/dev/null 2>&1";
    figures = std::system(cmd.c_str()) == 0;
  }
  if (o.json) {
    std::printf("%s\n", summary.dump(2).c_str());
  } else {
    const auto& e = plan.selection.best_evaluation;
    std::printf("scenario     %s\n", sc.name.c_str());
    std::printf("plan         MHD %.4f, margin %+.4f, %zu robots (seed %llu, %zu candidates, %.2f s)\n", e.indices.MHD,
                e.compatibility.margin, plan.references.agents.size(), static_cast<unsigned long long>(o.seed), o.samples,
                plan_wall);
    std::printf("run          %s%s%s\n", r.mission.completed ? "completed" : "NOT completed",
                r.mission.emergency_stopped ? ", EMERGENCY STOP: " : "", r.mission.failure.c_str());
    std::printf("success      %s (success = every robot kept contact during the push)\n", r.success ? "yes" : "no");
    std::printf("E            %.4f N\n", r.E);
    std::printf("delta        %.4f\n", r.delta);
    std::printf("deviation    max %.4f m, mean %.4f m, final %.4f m / %.4f rad\n", r.max_deviation, r.mean_deviation,
                r.final_error, r.final_angle_error);
    for (const auto& a : r.robots)
      std::printf("robot %-3u    tracking max %.4f m rms %.4f m (own estimate max %.4f m), contact %.1f %%, "
                  "E term %.3f N, %s / %s\n",
                  static_cast<unsigned>(a.node), a.max_tracking_error, a.rms_tracking_error,
                  a.telemetry.max_tracking_error, 100.0 * a.contact_fraction, a.mean_force, a.telemetry.phase.c_str(),
                  a.telemetry.last_stop_reason.c_str());
    std::printf("bus          %llu frames logged, %llu lost, %llu corrupted\n",
                static_cast<unsigned long long>(r.frames_logged), static_cast<unsigned long long>(r.bus.lost),
                static_cast<unsigned long long>(r.bus.corrupted));
    std::printf("time         %.1f s simulated in %.3f s wall (%.0fx real time), plan %.2f s\n", r.simulated_time,
                run_wall, run_wall > 0 ? r.simulated_time / run_wall : 0.0, plan_wall);
    if (r.feedback) {
      const auto& f = *r.feedback;
      std::printf("feedback     object poses %llu used, %llu rejected, %llu lost; correction max %.4f m / %.4f rad\n",
                  static_cast<unsigned long long>(f.used), static_cast<unsigned long long>(f.rejected),
                  static_cast<unsigned long long>(f.losses), f.max_offset, f.max_angle);
    } else {
      std::printf("feedback     none (open loop; --object-feedback corrects the references from the object's pose)\n");
    }
    for (const auto& ev : r.mission.events)
      if (ev.find(" object ") != std::string::npos) std::printf("event        %s\n", ev.c_str());
    if (r.mission.emergency_stopped) std::printf("fleet\n%s", r.mission.report.c_str());
    std::printf("wrote        %s/{plan.json,demo.json,trace.csv,bus.log%s}\n", o.out.c_str(),
                figures ? ",configuration.png,object_path.png,robot_paths.png" : "");
  }
  return r.success ? 0 : kExitNegativeOutcome;
}

}  // namespace

void addDemoCommand(CLI::App& app, int& status) {
  auto opts = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "The case study on emulated e-pucks: plan, stream over the emulated CAN bus, push with the firmware MPC");
  cmd->add_option("--out,-o", opts->out, "Output directory")->capture_default_str();
  cmd->add_option("--scenario", opts->scenario, "Scenario file (default: host/scenarios/demo.json)");
  cmd->add_option("--samples,-K", opts->samples, "Random candidates K")->check(CLI::Range(1, 10000000))->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Random seed (planner and bus)")->capture_default_str();
  cmd->add_option("--loss", opts->loss, "Frame loss probability on the bus")->check(CLI::Range(0.0, 0.9))->capture_default_str();
  cmd->add_option("--corruption", opts->corruption, "Frame corruption probability (CRC-detected)")
      ->check(CLI::Range(0.0, 0.9))
      ->capture_default_str();
  cmd->add_option("--latency-ms", opts->latency_ms, "Bus latency [ms]")->check(CLI::Range(0.0, 100.0))->capture_default_str();
  cmd->add_option("--silent-node", opts->silent_node, "Robot (1..n) whose transmitter dies during the run")
      ->check(CLI::Range(1, 127));
  cmd->add_option("--silent-at", opts->silent_at, "When it dies [s after the start]")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--stall-force", opts->stall_force, "Stepper stall force per robot [N]")
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  cmd->add_option("--contact-friction", opts->contact_friction,
                  "Bumper-object friction in the emulator (default: the scenario's contact_friction)")
      ->check(CLI::Range(0.0, 2.0));
  cmd->add_flag("--object-feedback", opts->object_feedback,
                "Correct the robots' references during the push from the object's pose (emulated motion capture)");
  cmd->add_option("--feedback-gain", opts->feedback_gain, "Object feedback: proportional gain K_p (position and angle)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--feedback-integral", opts->feedback_integral, "Object feedback: integral gain K_i [1/s]")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--pose-rate", opts->pose_rate, "Emulated motion capture rate [Hz]")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cmd->add_option("--pose-latency-ms", opts->pose_latency_ms, "Emulated motion capture latency [ms]")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--pose-noise-mm", opts->pose_noise_mm, "Emulated motion capture position noise (std. dev.) [mm]")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--pose-fails-at", opts->pose_fails_at, "Emulated motion capture stops at this time [s after the start]")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-figures", opts->no_figures, "Do not draw the figures");
  cmd->add_flag("--json", opts->json, "Print the summary as JSON");
  cmd->callback([opts, &status] { status = runDemo(*opts); });
}

}  // namespace pushgrasp::cli
