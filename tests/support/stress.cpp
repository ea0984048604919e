#include "support/stress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <fmt/format.h>
#include <map>
#include <stdexcept>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/io/run_outputs.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/pipeline.hpp"
#include "support/plan_checks.hpp"
#include "support/route_timing.hpp"

namespace coopmmr::testing {

namespace {

using Clock = std::chrono::steady_clock;

// Loads and plans seed's scenario; false with the outcome set when it
// stops there (invalid input, no plan, broken region guarantee).
bool Prepare(std::uint64_t seed, const ScenarioSource& source, StressCase& c, scenario::Scenario& s,
             sim::PlannedScenario& planned, std::string& text) {
  c.seed = seed;
  try {
    text = source(seed);
    s = scenario::ParseScenario(text, fmt::format("random_{}.yaml", seed));
    c.robots = static_cast<int>(s.robots.size());
    c.dynamic_obstacles = static_cast<int>(s.dynamic_obstacles.size());
    c.holonomic = !s.robots.empty() && s.robots.front().type.base_model == scenario::BaseModel::kHolonomic;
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

// Whether, at the first row whose step touches a dynamic obstacle, every
// robot's input is zero: the formation was standing still.
bool StandingWhenFirstStruck(const sim::RunResult& run, const verify::VerifyReport& measured) {
  auto standing = [&](std::size_t k) {
    return std::all_of(run.rows[k].inputs.begin(), run.rows[k].inputs.end(),
                       [](const Eigen::VectorXd& u) { return u.norm() == 0.0; });
  };
  for (std::size_t k = 0; k < measured.rows.size() && k < run.rows.size(); ++k)
    if (measured.rows[k].dynamic_margin <= 0.0) return standing(k) && (k == 0 || standing(k - 1));
  return false;
}

void WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void KeepMiss(const std::string& dir, const std::string& scenario_yaml, const io::MeasuredRun& m, const StressCase& c) {
  const std::filesystem::path to = std::filesystem::path(dir) / fmt::format("seed_{}", c.seed);
  std::filesystem::create_directories(to);
  WriteFile(to / "scenario.yaml", scenario_yaml);
  WriteFile(to / "trajectory.csv", io::TableToCsv(m.table));
  WriteFile(to / "summary.json", m.summary_json);
}

ScenarioSource RandomRooms(const scenario::RandomScenarioOptions& options) {
  return [options](std::uint64_t seed) { return scenario::RandomScenarioYaml(seed, options); };
}

// Zeroes every robot's input columns of `row` (the verifier's layout: t,
// the object's four, then per robot 3 + joints of state, then its inputs).
void HoldStill(const scenario::Scenario& s, std::vector<double>& row) {
  std::size_t c = 5;
  for (const auto& r : s.robots) {
    c += 3 + static_cast<std::size_t>(r.type.num_joints());
    for (int i = 0; i < r.type.num_inputs(); ++i) row.at(c++) = 0.0;
  }
}

}  // namespace

std::optional<double> StruckAfterTheEnd(const scenario::Scenario& s, const verify::TrajectoryTable& table, double seconds,
                                        double dt) {
  if (table.rows.empty()) throw std::runtime_error("StruckAfterTheEnd: trajectory has no rows");
  verify::TrajectoryTable held = table;
  const std::size_t last = held.rows.size() - 1;
  HoldStill(s, held.rows[last]);
  const double t_end = held.rows[last][0];
  for (int k = 1; k * dt <= seconds + 1e-9; ++k) {
    held.rows.push_back(held.rows[last]);
    held.rows.back()[0] = t_end + k * dt;
  }
  const verify::VerifyReport report = verify::VerifyRun(s, held);
  // Row `last` covers its step to the first held row: the first one after the end.
  for (std::size_t k = last; k < report.rows.size(); ++k)
    if (report.rows[k].dynamic_margin <= 0.0) return held.rows[k][0] - t_end;
  return std::nullopt;
}

StressCase StressPlan(std::uint64_t seed, const scenario::RandomScenarioOptions& options) {
  const auto t0 = Clock::now();
  StressCase c;
  scenario::Scenario s;
  sim::PlannedScenario planned;
  std::string text;
  if (Prepare(seed, RandomRooms(options), c, s, planned, text)) c.outcome = "plan solved";
  c.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return c;
}

StressCase StressRun(std::uint64_t seed, const scenario::RandomScenarioOptions& options, double solve_time_cap,
                     const std::function<void(nmpc::ControllerOptions&)>& adjust_controller,
                     const std::string& keep_misses_in) {
  return StressRun(seed, RandomRooms(options), solve_time_cap, adjust_controller, keep_misses_in);
}

StressCase StressRun(std::uint64_t seed, const ScenarioSource& source, double solve_time_cap,
                     const std::function<void(nmpc::ControllerOptions&)>& adjust_controller,
                     const std::string& keep_misses_in) {
  const auto t0 = Clock::now();
  StressCase c;
  scenario::Scenario s;
  sim::PlannedScenario planned;
  std::string text;
  if (Prepare(seed, source, c, s, planned, text)) {
    sim::RunScenarioOptions run_options;
    run_options.solve_time_cap = solve_time_cap;
    run_options.adjust_controller = adjust_controller;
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
    for (const auto& h : run.horizons)
      if (h.executed && !(h.max_violation <= 1e-6)) {
        c.unsafe = true;
        c.detail = fmt::format("the plan executed at t0 = {} breaks a constraint by {}", h.t0, h.max_violation);
      }
    for (const auto& check : m.measured.checks) {
      if (check.ok || check.name.rfind("object at the goal", 0) == 0) continue;
      const std::string what = fmt::format("{}: {} ({}, {})", check.name, check.value, check.limit, check.where);
      if (check.name.rfind("dynamic margin", 0) == 0 && StandingWhenFirstStruck(run, m.measured)) {
        c.struck_while_standing = true;
        c.detail = "struck while standing: " + what + (run.reason.empty() ? "" : "; " + run.reason);
      } else {
        c.unsafe = true;
        c.detail = what;
      }
    }
    if (Verdict(c) == "failed safely")
      c.struck_after_end_s = StruckAfterTheEnd(s, m.table, s.planner.horizon, s.planner.dt).value_or(-1.0);
    if (Verdict(c) != "reached" && !s.dynamic_obstacles.empty()) {
      c.route_timing_checked = true;
      const RouteTimingSearch search(s, planned);
      c.route_timing_s = search.Earliest(s.planner.d_safe_dyn, s.planner.v_op);
      c.route_timing_top_speed_s = search.Earliest(s.planner.d_safe_dyn, TopBaseSpeed(s));
    }
    if (!keep_misses_in.empty() && Verdict(c) != "reached") KeepMiss(keep_misses_in, text, m, c);
  }
  c.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return c;
}

std::string StressReport(const std::vector<StressCase>& cases) {
  std::map<std::string, int> outcomes;
  int unsafe = 0, struck = 0;
  double seconds = 0.0;
  for (const auto& c : cases) {
    ++outcomes[c.outcome];
    unsafe += c.unsafe;
    struck += c.struck_while_standing;
    seconds += c.seconds;
  }
  std::string out = fmt::format(
      "{} cases, {} unsafe, {} struck by a dynamic obstacle while standing, {:.1f} s in all\n\n"
      "| outcome | cases | share |\n|---|---|---|\n",
      cases.size(), unsafe, struck, seconds);
  for (const auto& [name, n] : outcomes)
    out += fmt::format("| {} | {} | {:.1f} % |\n", name, n, 100.0 * n / std::max<std::size_t>(1, cases.size()));
  for (const auto& c : cases)
    if (c.unsafe || c.struck_while_standing)
      out += fmt::format("\n{} seed {}: {}\n", c.unsafe ? "UNSAFE" : "STRUCK", c.seed, c.detail);
  return out;
}

std::string Verdict(const StressCase& c) {
  if (c.unsafe) return "unsafe while moving";
  if (c.struck_while_standing) return "struck while standing";
  if (c.outcome == "reached") return "reached";
  return "failed safely";
}

namespace {

// "| key | runs | reached | share |" rows of the cases grouped by key(c).
template <class Key>
std::string ReachedBy(const std::vector<StressCase>& cases, const std::string& title, Key key) {
  std::map<std::string, std::pair<int, int>> rows;  // runs, reached
  for (const auto& c : cases) {
    auto& [runs, reached] = rows[key(c)];
    ++runs;
    reached += c.outcome == "reached";
  }
  std::string out = fmt::format("| {} | runs | reached | share |\n|---|---|---|---|\n", title);
  for (const auto& [k, v] : rows)
    out += fmt::format("| {} | {} | {} | {:.1f} % |\n", k, v.first, v.second, 100.0 * v.second / std::max(1, v.first));
  return out + "\n";
}

std::string RouteTimingNote(const StressCase& c) {
  if (!c.route_timing_checked) return "";
  auto said = [](const std::optional<double>& t) { return t ? fmt::format("arrives at {:.2f} s", *t) : std::string("none"); };
  return fmt::format("; a timing along the route with foresight: at v_op {}, at top speed {}", said(c.route_timing_s),
                     said(c.route_timing_top_speed_s));
}

}  // namespace

std::string CampaignReport(const std::vector<StressCase>& cases) {
  std::map<std::string, int> verdicts{{"reached", 0}, {"failed safely", 0}, {"struck while standing", 0}, {"unsafe while moving", 0}};
  double seconds = 0.0;
  for (const auto& c : cases) {
    ++verdicts[Verdict(c)];
    seconds += c.seconds;
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, cases.size()));
  std::string out = fmt::format("{} runs, {:.0f} s of wall time in all\n\n| verdict | runs | share |\n|---|---|---|\n",
                                cases.size(), seconds);
  for (const char* v : {"reached", "failed safely", "struck while standing", "unsafe while moving"})
    out += fmt::format("| {} | {} | {:.1f} % |\n", v, verdicts[v], 100.0 * verdicts[v] / n);
  std::string soon;
  int struck_after_end = 0;
  for (const auto& c : cases)
    if (c.struck_after_end_s >= 0.0) {
      ++struck_after_end;
      soon += fmt::format("{}{} ({:.2f} s)", soon.empty() ? "" : ", ", c.seed, c.struck_after_end_s);
    }
  out += fmt::format("\nOf the {} failed safely, {} end with the team standing where a mover runs into it within T_h "
                     "of the last row{}{}\n\n",
                     verdicts["failed safely"], struck_after_end, struck_after_end ? ": " : "", soon);
  std::string paced, fast;
  int checked = 0, without = 0, without_fast = 0;
  for (const auto& c : cases)
    if (c.route_timing_checked) {
      ++checked;
      if (!c.route_timing_s) paced += fmt::format("{}{}", without++ ? ", " : "", c.seed);
      if (!c.route_timing_top_speed_s) fast += fmt::format("{}{}", without_fast++ ? ", " : "", c.seed);
    }
  out += fmt::format("Of the {} misses with movers, {} have no timing along their route at the reference's pace (waiting "
                     "or backing up, the movers' futures known) that keeps the formation's NMPC discs d_safe_dyn clear of "
                     "them{}{}; {} have none even at the bases' top speed{}{}\n\n",
                     checked, without, without ? ": " : "", paced, without_fast, without_fast ? ": " : "", fast);
  out += ReachedBy(cases, "robots", [](const StressCase& c) { return std::to_string(c.robots); });
  out += ReachedBy(cases, "base", [](const StressCase& c) { return std::string(c.holonomic ? "holonomic" : "differential drive"); });
  out += ReachedBy(cases, "movers", [](const StressCase& c) { return std::to_string(c.dynamic_obstacles); });
  out += "| seed | robots | base | movers | verdict | outcome | why |\n|---|---|---|---|---|---|---|\n";
  for (const auto& c : cases)
    if (Verdict(c) != "reached")
      out += fmt::format("| {} | {} | {} | {} | {} | {} | {}{}{} |\n", c.seed, c.robots, c.holonomic ? "holonomic" : "diff. drive",
                         c.dynamic_obstacles, Verdict(c), c.outcome, c.detail.empty() ? "(no reason given)" : c.detail,
                         c.struck_after_end_s >= 0.0
                             ? fmt::format("; a mover runs into the standing team {:.2f} s after the end", c.struck_after_end_s)
                             : "",
                         RouteTimingNote(c));
  return out;
}

}  // namespace coopmmr::testing
