// The integration tests' plan: a scenario file (path from the source root) with its agents
// made differential drive (e-pucks), 200 candidates, seed 1; requires a solved selection.
#pragma once

#include <catch2/catch.hpp>

#include <string>

#include "pushgrasp/planner/planner.hpp"
#include "scenario_json.hpp"

namespace pushgrasp::testing {

inline planner::Plan diffDrivePlan(const std::string& scenario) {
  planner::Scenario sc = cli::readScenario(std::string(PUSHGRASP_SOURCE_DIR) + "/" + scenario);
  sc.agents.kind = planner::AgentKind::DifferentialDrive;
  planner::SelectionOptions so;
  so.samples = 200;
  so.seed = 1;
  planner::Plan plan = planner::planScenario(sc, so);
  REQUIRE(plan.selection.status == planner::PlannerStatus::Solved);
  return plan;
}

}  // namespace pushgrasp::testing
