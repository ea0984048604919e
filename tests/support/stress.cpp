#include "support/stress.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/io/run_outputs.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/pipeline.hpp"
#include "support/plan_checks.hpp"

namespace coopmmr::testing {

namespace {

using Clock = std::chrono::steady_clock;

// Loads and plans seed's scenario; false with the outcome set when it
// stops there (invalid input, no plan, broken region guarantee).
bool Prepare(std::uint64_t seed, const scenario::RandomScenarioOptions& options, StressCase& c, scenario::Scenario& s,
             sim::PlannedScenario& planned) {
  c.seed = seed;
  try {
    s = scenario::ParseScenario(scenario::RandomScenarioYaml(seed, options), fmt::format("random_{}.yaml", seed));
    c.robots = static_cast<int>(s.robots.size());
    c.dynamic_obstacles = static_cast<int>(s.dynamic_obstacles.size());
    planned = sim::PlanScenario(s);
  } catch (const scenario::ScenarioError& e) {
    c.outcome = "invalid: " + e.message().substr(0, e.message().find(':'));
    c.detail = e.what();
    return false;
  }
  if (!planned.plan.ok()) {
    c.outcome = std::string("no plan: ") + global::ToString(planned.plan.status);
    c.detail = planned.plan.reason;
    return false;
  }
  const PlanCheck check = CheckPlan(global::MakeGlobalProblem(s, planned.formation_radius), planned.plan);
  if (!check.ok()) {
    c.outcome = "plan breaks a region guarantee";
    c.unsafe = true;
    c.detail = check.Summary();
    return false;
  }
  return true;
}

bool AllFinite(const verify::TrajectoryTable& t) {
  for (const auto& row : t.rows)
    for (double v : row)
      if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

StressCase StressPlan(std::uint64_t seed, const scenario::RandomScenarioOptions& options) {
  const auto t0 = Clock::now();
  StressCase c;
  scenario::Scenario s;
  sim::PlannedScenario planned;
  if (Prepare(seed, options, c, s, planned)) c.outcome = "plan solved";
  c.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return c;
}

StressCase StressRun(std::uint64_t seed, const scenario::RandomScenarioOptions& options, double solve_time_cap) {
  const auto t0 = Clock::now();
  StressCase c;
  scenario::Scenario s;
  sim::PlannedScenario planned;
  if (Prepare(seed, options, c, s, planned)) {
    sim::RunScenarioOptions run_options;
    run_options.solve_time_cap = solve_time_cap;
    const sim::RunResult run = sim::RunScenario(s, planned, run_options);
    const io::MeasuredRun m = io::MeasureRun(s, run, planned.plan.path_length);
    c.horizons = static_cast<int>(run.horizons.size());
    c.failed_horizons = run.failures;
    c.outcome = run.reached() ? "reached" : std::string("not reached: ") + sim::ToString(run.status);
    c.detail = run.reason;
    if (!AllFinite(m.table)) {
      c.unsafe = true;
      c.detail = "a NaN or infinite number in the trajectory";
    }
    for (const auto& check : m.measured.checks)
      if (!check.ok && check.name.rfind("object at the goal", 0) != 0) {
        c.unsafe = true;
        c.detail = fmt::format("{}: {} ({}, {})", check.name, check.value, check.limit, check.where);
      }
  }
  c.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return c;
}

std::string StressReport(const std::vector<StressCase>& cases) {
  std::map<std::string, int> outcomes;
  int unsafe = 0;
  double seconds = 0.0;
  for (const auto& c : cases) {
    ++outcomes[c.outcome];
    unsafe += c.unsafe;
    seconds += c.seconds;
  }
  std::string out = fmt::format("{} cases, {} unsafe, {:.1f} s in all\n\n| outcome | cases | share |\n|---|---|---|\n",
                                cases.size(), unsafe, seconds);
  for (const auto& [name, n] : outcomes)
    out += fmt::format("| {} | {} | {:.1f} % |\n", name, n, 100.0 * n / std::max<std::size_t>(1, cases.size()));
  for (const auto& c : cases)
    if (c.unsafe) out += fmt::format("\nUNSAFE seed {}: {}\n", c.seed, c.detail);
  return out;
}

}  // namespace coopmmr::testing
