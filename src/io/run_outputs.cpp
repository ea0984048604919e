#include "coopmmr/io/run_outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace coopmmr::io {

namespace {

std::string Join(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + cells[i];
  return line + "\n";
}

// JSON has no infinity: a margin never measured (no dynamic obstacle) is null.
nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

struct Stats {
  double min = 0, mean = 0, sd = 0, max = 0, sum = 0;
};

Stats Of(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  s.min = s.max = v.front();
  for (double x : v) {
    s.sum += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean = s.sum / static_cast<double>(v.size());
  double var = 0;
  for (double x : v) var += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(var / static_cast<double>(v.size()));
  return s;
}

}  // namespace

verify::TrajectoryTable TrajectoryTableOf(const scenario::Scenario& s, const sim::RunResult& run) {
  verify::TrajectoryTable table;
  table.header = verify::ExpectedColumns(s);
  for (const auto& r : run.rows) {
    std::vector<double> cells = {r.t, r.state.object.x, r.state.object.y, r.state.object.z, r.state.object.yaw};
    for (std::size_t i = 0; i < r.state.robots.size(); ++i) {
      cells.insert(cells.end(), r.state.robots[i].begin(), r.state.robots[i].end());
      cells.insert(cells.end(), r.inputs[i].begin(), r.inputs[i].end());
    }
    table.rows.push_back(std::move(cells));
  }
  return table;
}

std::string TrajectoryToCsv(const scenario::Scenario& s, const sim::RunResult& run) {
  return TableToCsv(TrajectoryTableOf(s, run));
}

std::string TableToCsv(const verify::TrajectoryTable& table) {
  std::string out = Join(table.header);
  std::vector<std::string> cells;
  for (const auto& row : table.rows) {
    cells.clear();
    for (double v : row) cells.push_back(fmt::format("{:.17g}", v));
    out += Join(cells);
  }
  return out;
}

namespace {

// A row stands when its object moves less than this on to the next row:
// 1 mm per step is 4 mm/s at the paper's dt, far below any motion the
// planner means (v_op is 0.15 m/s).
constexpr double kStandingStep = 1e-3;
// A stall: less than 5 cm along the reference in 12 s (four of the paper's
// horizons), where the reference asks for 1.8 m.
constexpr double kStallWindow = 12.0, kStallProgress = 0.05;

bool Stands(const sim::RunResult& run, std::size_t k) {
  return (run.rows[k + 1].state.object.xy() - run.rows[k].state.object.xy()).norm() < kStandingStep;
}

}  // namespace

double StandingTime(const sim::RunResult& run, double from, double to) {
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < run.rows.size(); ++k)
    if (run.rows[k].t >= from - 1e-9 && run.rows[k].t < to - 1e-9 && Stands(run, k)) total += run.rows[k + 1].t - run.rows[k].t;
  return total;
}

double HorizonStanding(const sim::RunResult& run, const sim::HorizonRecord& h) {
  const auto next = std::upper_bound(run.horizons.begin(), run.horizons.end(), h.t0,
                                     [](double t, const sim::HorizonRecord& o) { return t < o.t0; });
  const double end = next != run.horizons.end() ? next->t0 : run.rows.empty() ? h.t0 : run.rows.back().t;
  return StandingTime(run, h.t0, end);
}

bool Stalled(const sim::RunResult& run, const sim::HorizonRecord& h) {
  // The latest horizon at least kStallWindow before this one.
  const sim::HorizonRecord* earlier = nullptr;
  for (const auto& o : run.horizons)
    if (o.t0 <= h.t0 - kStallWindow + 1e-9) earlier = &o;
  return earlier && h.progress - earlier->progress < kStallProgress;
}

double LongestStanding(const sim::RunResult& run) {
  double longest = 0.0, current = 0.0;
  for (std::size_t k = 0; k + 1 < run.rows.size(); ++k) {
    current = Stands(run, k) ? current + (run.rows[k + 1].t - run.rows[k].t) : 0.0;
    longest = std::max(longest, current);
  }
  return longest;
}

std::string SummaryToJson(const sim::RunResult& run, const verify::VerifyReport& measured, double planned_path_length) {
  nlohmann::json j;
  j["status"] = run.reached() ? "reached" : "failed";
  if (!run.reached()) j["reason"] = run.reason;
  j["time_to_goal"] = run.reached() ? nlohmann::json(run.time_to_goal) : nlohmann::json(nullptr);
  double length = 0.0;
  for (std::size_t k = 1; k < run.rows.size(); ++k)
    length += (run.rows[k].state.object.xy() - run.rows[k - 1].state.object.xy()).norm();
  j["path_length"] = length;
  j["planned_path_length"] = planned_path_length;
  j["min_static_margin"] = Finite(measured.min_static_margin);
  j["min_dynamic_margin"] = Finite(measured.min_dynamic_margin);
  j["min_base_separation"] = Finite(measured.min_base_separation);
  j["max_grasp_error"] = measured.max_grasp_error;
  j["max_approach_error"] = measured.max_approach_error;
  j["verified"] = measured.ok();

  std::vector<double> solve, iterations;
  nlohmann::json horizons = nlohmann::json::array();
  const double end = run.rows.empty() ? 0.0 : run.rows.back().t;
  int stalled_horizons = 0;
  for (const auto& h : run.horizons) {
    solve.push_back(h.solve_time);
    iterations.push_back(h.iterations);
    const bool is_stalled = Stalled(run, h);
    stalled_horizons += is_stalled ? 1 : 0;
    horizons.push_back({{"t0", h.t0},
                        {"solve_time_s", h.solve_time},
                        {"iterations", h.iterations},
                        {"status", h.status()},
                        {"solver_status", solver::ToString(h.solver_status)},
                        {"fell_back_to_ipopt", h.fell_back},
                        {"restorations", h.restorations},
                        {"evasive", h.evasive},
                        {"elastic", h.elastic},
                        {"backup", h.backup},
                        {"escape", h.escape},
                        {"retreat", h.retreat},
                        {"setup_time_s", h.setup_time},
                        {"evaluation_time_s", h.eval_time},
                        {"linear_solver_time_s", h.linear_solver_time},
                        {"max_violation", h.max_violation},
                        {"variables", h.num_variables},
                        {"constraints", h.num_constraints},
                        {"progress_m", h.progress},
                        {"standing_s", HorizonStanding(run, h)},
                        {"region", h.region},
                        {"pulled", h.pulled},
                        {"stalled", is_stalled},
                        {"prepared", h.prepared},
                        {"preparation_time_s", h.preparation_time},
                        {"preparation_iterations", h.preparation_iterations},
                        {"kept_dynamic_margin", h.kept_dynamic_margin < solver::kInfinity ? nlohmann::json(h.kept_dynamic_margin)
                                                                                        : nlohmann::json(nullptr)}});
  }
  const Stats st = Of(solve);
  j["solve_time_s"] = {{"min", st.min}, {"mean", st.mean}, {"sd", st.sd}, {"max", st.max}};
  // What the horizons cost before they started, beside their latency above.
  std::vector<double> preparation, both;
  for (const auto& h : run.horizons) {
    preparation.push_back(h.preparation_time);
    both.push_back(h.preparation_time + h.solve_time);
  }
  const Stats sp = Of(preparation), sb = Of(both);
  j["preparation_time_s"] = {{"min", sp.min}, {"mean", sp.mean}, {"sd", sp.sd}, {"max", sp.max}};
  j["solve_and_preparation_time_s"] = {{"min", sb.min}, {"mean", sb.mean}, {"sd", sb.sd}, {"max", sb.max}};
  j["prepared_horizons"] = std::count_if(run.horizons.begin(), run.horizons.end(), [](const auto& h) { return h.prepared; });
  j["iterations"] = {{"mean", Of(iterations).mean}, {"max", Of(iterations).max}};
  j["failed_horizons"] = run.failures;
  j["standing_time_s"] = StandingTime(run, 0.0, end);
  j["longest_standing_s"] = LongestStanding(run);
  j["stalled_horizons"] = stalled_horizons;
  j["pulled_horizons"] = std::count_if(run.horizons.begin(), run.horizons.end(), [](const auto& h) { return h.pulled; });
  j["evasive_horizons"] = std::count_if(run.horizons.begin(), run.horizons.end(), [](const auto& h) { return h.evasive; });
  j["elastic_horizons"] = std::count_if(run.horizons.begin(), run.horizons.end(), [](const auto& h) { return h.elastic; });
  j["backup_horizons"] = std::count_if(run.horizons.begin(), run.horizons.end(), [](const auto& h) { return h.backup; });
  j["escape_horizons"] = std::count_if(run.horizons.begin(), run.horizons.end(), [](const auto& h) { return h.escape; });
  j["retreat_horizons"] = std::count_if(run.horizons.begin(), run.horizons.end(), [](const auto& h) { return h.retreat; });

  // Table 3's control effort: ||u^k||_2 of the whole team's input at each
  // executed step; its sum, mean and standard deviation.
  std::vector<double> norms;
  for (std::size_t k = 0; k + 1 < run.rows.size(); ++k) {
    double sq = 0.0;
    for (const auto& u : run.rows[k].inputs) sq += u.squaredNorm();
    norms.push_back(std::sqrt(sq));
  }
  const Stats e = Of(norms);
  j["control_effort"] = {{"sum_norm", e.sum}, {"mean_norm", e.mean}, {"sd_norm", e.sd}};
  j["horizons"] = horizons;
  return j.dump(2) + "\n";
}

MeasuredRun MeasureRun(const scenario::Scenario& s, const sim::RunResult& run, double planned_path_length) {
  MeasuredRun out;
  out.table = TrajectoryTableOf(s, run);
  out.measured = verify::VerifyRun(s, out.table);
  out.summary_json = SummaryToJson(run, out.measured, planned_path_length);
  return out;
}

}  // namespace coopmmr::io
