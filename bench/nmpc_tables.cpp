// The online stage's tables (issue 3): the paper's Table 3 on compare.yaml
// (differential drive against holonomic bases, same robots otherwise) and
// the scaling of one horizon's solve with team size and horizon length,
// with where the solve time goes. Prints Markdown tables.
//
//   ./build/bench/nmpc_tables [table3|solvers|solvers_fast|scaling|team|horizon|big|replan|replan_teams|all]
//
// replan: compare, paper_hw and paper_sim executing T_e = 3 s of each plan
// and re-planning every control period (T_e = T_c), both backends;
// replan_teams: teams of 2, 3, 5 and 8 robots the same way, 12 s each.
//
// solvers: both NLP backends side by side (compare with both base models,
// teams of 2, 3, 5, paper_sim); solvers_fast leaves paper_sim out.

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <numeric>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/io/run_outputs.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/closed_loop.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "coopmmr/solver/retained_memory.hpp"

using namespace coopmmr;

namespace {

struct Stats {
  double min = 0, mean = 0, sd = 0, max = 0, sum = 0;
};

Stats Of(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  s.sum = std::accumulate(v.begin(), v.end(), 0.0);
  s.mean = s.sum / static_cast<double>(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(v.size()));
  return s;
}

scenario::Scenario Load(const std::string& name) {
  return scenario::LoadScenario(std::string(COOPMMR_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

// horizon_steps > 0 overrides N_h; uncapped lifts the real-time cap on each
// solve (for timing the solves themselves rather than the closed loop).
sim::RunResult Run(const scenario::Scenario& s, int horizon_steps = -1, bool uncapped = false, bool prepare = true) {
  const auto formation = robot::NominalFormation(s, s.object.start);
  if (formation.status != robot::FormationStatus::kOk) throw std::runtime_error(formation.message);
  const auto plan = global::PlanGlobal(global::MakeGlobalProblem(s, formation.radius));
  if (!plan.ok()) throw std::runtime_error(plan.reason);
  const auto model = sim::MakeFormationModel(s, formation.robots);
  auto options = sim::MakeControllerOptions(s);
  if (horizon_steps > 0) options.horizon_steps = horizon_steps;
  if (uncapped) options.solver.max_cpu_time = options.cold_start_max_cpu_time = 120.0;
  options.prepare_next_plan = prepare;
  nmpc::NmpcController controller(model, sim::MakeRoute(plan), options, solver::MakeSolver(s.planner.solver));
  return sim::RunClosedLoop(s, controller, sim::StartState(s, formation.robots));
}

std::vector<double> Norms(const sim::RunResult& r) {
  std::vector<double> n;
  for (std::size_t k = 0; k + 1 < r.rows.size(); ++k) {
    double sq = 0;
    for (const auto& u : r.rows[k].inputs) sq += u.squaredNorm();
    n.push_back(std::sqrt(sq));
  }
  return n;
}

void Table3() {
  scenario::Scenario diff = Load("compare");
  scenario::Scenario holo = diff;
  for (auto& r : holo.robots) r.type.base_model = scenario::BaseModel::kHolonomic;
  // The holonomic base's extra input vy gets v's weight.
  auto& w = holo.planner.weights.control;
  w.insert(w.begin() + 1, w.front());
  std::cout << "| bases | reached | horizons | solve min | solve mean ± sd | solve max | first (cold) solve | "
               "iterations mean | effort sum ||u|| | effort mean ± sd ||u|| |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, s] : {std::pair{"differential drive", diff}, std::pair{"holonomic", holo}}) {
    const sim::RunResult r = Run(s);
    std::vector<double> t, it;
    for (const auto& h : r.horizons) {
      t.push_back(h.solve_time);
      it.push_back(h.iterations);
    }
    const Stats st = Of(t), e = Of(Norms(r));
    std::cout << fmt::format("| {} | {} at {:.2f} s | {} | {:.3f} s | {:.3f} ± {:.3f} s | {:.3f} s | {:.3f} s | {:.1f} | {:.2f} | {:.3f} ± {:.3f} |\n",
                             name, r.reached() ? "yes" : "no", r.rows.back().t, r.horizons.size(), st.min, st.mean, st.sd,
                             st.max, t.front(), Of(it).mean, e.sum, e.mean, e.sd);
  }
}

// n robots around a round plate (24-gon) in an open room, 6 m straight route
// with one crate to pass; every robot of compare.yaml's type.
scenario::Scenario Team(int n) {
  scenario::Scenario s = Load("compare");
  s.name = fmt::format("team_{}", n);
  const double spacing = 0.75;  // m between neighbouring grasps
  const double rho = std::max(0.3, n * spacing / (2 * M_PI));
  s.workspace = geometry::Box({0.0, 0.0}, {12.0, 8.0});
  s.static_obstacles = {{{5.5, 0.0}, {6.5, 0.0}, {6.5, 1.5}, {5.5, 1.5}}};
  s.dynamic_obstacles.front().waypoints = {{0.0, {8.0, 7.5}}, {10.0, {8.0, 7.5}}, {40.0, {8.0, 0.5}}, {90.0, {8.0, 0.5}}};
  s.object.footprint.clear();
  for (int i = 0; i < 24; ++i) s.object.footprint.push_back(rho * geometry::Vec2(std::cos(M_PI * i / 12), std::sin(M_PI * i / 12)));
  const scenario::RobotSpec proto = s.robots.front();
  s.robots.clear();
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    scenario::RobotSpec r = proto;
    r.grasp_position = Eigen::Vector3d(rho * std::cos(a), rho * std::sin(a), 0.0);
    r.grasp_yaw = a + M_PI;
    s.robots.push_back(r);
  }
  s.object.start = {2.0, 4.0, 0.2, 0.0};
  s.object.goal = {10.0, 4.0, 0.2, 0.0};
  s.planner.max_time = 4 * s.planner.execute;  // a cold start and three warm horizons
  return s;
}

// The warm horizons twice: as a run makes them (each prepared during the
// last T_e, so in this open room mostly the set-up) and without preparation
// (each solved from the shifted plan: the solver's own scaling). The cold
// start's time per iteration and its split show where the time goes.
void ScalingRow(const std::string& label, const scenario::Scenario& s, int steps) {
  const sim::RunResult prepared = Run(s, steps, /*uncapped=*/true);
  const sim::RunResult shifted = Run(s, steps, /*uncapped=*/true, /*prepare=*/false);
  // Solve times and iterations of the warm-started horizons (all but the first).
  auto warm = [](const sim::RunResult& r) {
    std::vector<double> t, it;
    for (std::size_t k = 1; k < r.horizons.size(); ++k) {
      t.push_back(r.horizons[k].solve_time);
      it.push_back(r.horizons[k].iterations);
    }
    return std::pair{Of(t), Of(it)};
  };
  const Stats ready = warm(prepared).first;
  const auto [solved, iterations] = warm(shifted);
  const auto& first = shifted.horizons.front();
  const double per_iteration = first.iterations > 0 ? 1e3 * first.solve_time / first.iterations : 0.0;
  std::cout << fmt::format(
      "| {} | {} | {} x {} | {:.3f} / {:.3f} s | {:.3f} / {:.3f} s, {:.1f} it | {:.3f} s / {} | {:.1f} ms | {:.0f} % | {:.0f} % | {:.0f} % |\n",
      label, steps, first.num_variables, first.num_constraints, ready.mean, ready.max, solved.mean, solved.max,
      iterations.mean, first.solve_time, first.iterations, per_iteration, 100 * first.eval_time / first.solve_time,
      100 * first.linear_solver_time / first.solve_time,
      100 * (1 - (first.eval_time + first.linear_solver_time) / first.solve_time));
}

// Both backends on the same closed loop, real-time caps as in a run.
void SolverRow(const std::string& label, scenario::Scenario s, const std::string& solver, bool uncapped) {
  s.planner.solver = solver;
  const sim::RunResult r = Run(s, -1, uncapped);
  std::vector<double> t, it, eval, lin;
  int fallbacks = 0;
  for (const auto& h : r.horizons) {
    t.push_back(h.solve_time);
    it.push_back(h.iterations);
    eval.push_back(h.eval_time);
    lin.push_back(h.linear_solver_time);
    fallbacks += h.fell_back ? 1 : 0;
  }
  std::vector<double> warm(t.begin() + (t.size() > 1 ? 1 : 0), t.end());
  const Stats all = Of(t), w = Of(warm);
  const double total = all.sum > 0 ? all.sum : 1.0;
  std::cout << fmt::format(
      "| {} | {} | {} | {} | {:.3f} | {:.3f} ± {:.3f} | {:.3f} | {:.3f} ± {:.3f} | {:.3f} | {:.1f} | {:.0f} % | {:.0f} % | {:.0f} % | {} |\n",
      label, solver, r.reached() ? fmt::format("yes, {:.2f} s", r.rows.back().t) : "no: " + r.reason, t.size(), all.min,
      all.mean, all.sd, all.max, w.mean, w.sd, w.max, Of(it).mean, 100 * Of(eval).sum / total, 100 * Of(lin).sum / total,
      100 * (1 - (Of(eval).sum + Of(lin).sum) / total), fallbacks);
}

void SolverTable(bool with_paper_sim) {
  std::cout << "| scenario | backend | reached | horizons | solve min (s) | solve mean ± sd (s) | solve max (s) | warm mean ± sd (s) | "
               "warm max (s) | iterations mean | evaluation | factorisation + solves | rest | fallbacks to Ipopt |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  scenario::Scenario holo = Load("compare");
  for (auto& r : holo.robots) r.type.base_model = scenario::BaseModel::kHolonomic;
  auto& w = holo.planner.weights.control;
  w.insert(w.begin() + 1, w.front());
  for (const char* solver : {"interior_point", "ipopt"}) SolverRow("compare, differential drive", Load("compare"), solver, false);
  for (const char* solver : {"interior_point", "ipopt"}) SolverRow("compare, holonomic", holo, solver, false);
  for (int n : {2, 3, 5})
    for (const char* solver : {"interior_point", "ipopt"})
      SolverRow(fmt::format("team of {} (uncapped)", n), Team(n), solver, true);
  if (with_paper_sim)
    for (const char* solver : {"interior_point", "ipopt"}) SolverRow("paper_sim", Load("paper_sim"), solver, false);
}

// One closed loop at the scenario's T_e or at T_e = T_c, real-time caps as
// in a run (0.9 T_e per warm horizon). "motion max" leaves out the first
// plan, made from rest before the team moves; "over 0.25 s" counts every
// solve slower than one control period. Solve times are each horizon's wait
// once it starts (set-ups included); "prepared" counts the horizons that went
// on from the plan prepared during the last T_e, whose cost is the last column.
void ReplanRow(const std::string& label, scenario::Scenario s, const std::string& solver, bool every_step) {
  s.planner.solver = solver;
  if (every_step) s.planner.execute = s.planner.dt;
  const sim::RunResult r = Run(s);
  std::vector<double> t, it, motion;
  double eval = 0, lin = 0;
  int slow = 0, prepared = 0;
  std::vector<double> preparation;
  for (std::size_t k = 0; k < r.horizons.size(); ++k) {
    const auto& h = r.horizons[k];
    preparation.push_back(h.preparation_time);
    prepared += h.prepared ? 1 : 0;
    t.push_back(h.solve_time);
    it.push_back(h.iterations);
    if (k > 0) motion.push_back(h.solve_time);
    eval += h.eval_time;
    lin += h.linear_solver_time;
    slow += h.solve_time > 0.25 ? 1 : 0;
  }
  const Stats all = Of(t), m = Of(motion);
  const double total = all.sum > 0 ? all.sum : 1.0;
  std::cout << fmt::format(
      "| {} | {:.2f} s | {} | {} | {} ({}) | {:.3f} | {:.3f} ± {:.3f} | {:.3f} | {:.3f} | {} | {:.1f} | {:.0f} % | {:.0f} % | {:.0f} % | {} | {:.3f} / {:.3f} |\n",
      label, s.planner.execute, solver, r.reached() ? fmt::format("yes, {:.2f} s", r.rows.back().t) : "no: " + r.reason,
      t.size(), r.failures, all.min, all.mean, all.sd, all.max, m.max, slow, Of(it).mean, 100 * eval / total,
      100 * lin / total, 100 * (1 - (eval + lin) / total), prepared, Of(preparation).mean, Of(preparation).max);
}

void ReplanHeader() {
  std::cout << "| scenario | T_e | backend | reached | horizons (not executed) | solve min (s) | solve mean ± sd (s) | "
               "solve max (s) | motion max (s) | over 0.25 s | iterations mean | evaluation | factorisation + solves | rest | "
               "prepared | preparation mean / max (s) |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
}

void ReplanTable() {
  ReplanHeader();
  for (const char* name : {"compare", "paper_hw", "paper_sim"})
    for (bool every_step : {false, true})
      for (const char* solver : {"interior_point", "ipopt"}) ReplanRow(name, Load(name), solver, every_step);
}

void ReplanTeamsTable() {
  ReplanHeader();
  for (int n : {2, 3, 5, 8})
    for (bool every_step : {false, true})
      for (const char* solver : {"interior_point", "ipopt"}) {
        scenario::Scenario s = Team(n);
        s.planner.max_time = 12.0;
        ReplanRow(fmt::format("team of {}", n), s, solver, every_step);
      }
}

void ScalingHeader() {
  std::cout << "| robots | N_h | variables x constraints | warm, prepared: mean / max | warm, not prepared: mean / max, "
               "iterations | cold solve / iterations | cold: per iteration | in evaluation | in linear algebra | rest |\n"
               "|---|---|---|---|---|---|---|---|---|---|\n";
}

}  // namespace

int main(int argc, char** argv) {
  coopmmr::solver::RetainFreedMemory();  // as the CLI does: the same solve times
  const std::string what = argc > 1 ? argv[1] : "all";
  try {
    if (what == "table3" || what == "all") Table3();
    if (what == "solvers" || what == "solvers_fast" || what == "all") SolverTable(what != "solvers_fast");
    if (what == "replan" || what == "all") ReplanTable();
    if (what == "replan_teams" || what == "all") ReplanTeamsTable();
    if (what == "scaling" || what == "team" || what == "horizon" || what == "big" || what == "all") ScalingHeader();
    if (what == "big")  // the large teams alone: their cold starts take minutes
      for (int n : {8, 10}) ScalingRow(std::to_string(n), Team(n), 36);
    if (what == "scaling" || what == "team" || what == "all")
      for (int n : {2, 3, 5, 8, 10}) ScalingRow(std::to_string(n), Team(n), 36);
    if (what == "scaling" || what == "horizon" || what == "all")
      for (int steps : {12, 24, 36, 48}) ScalingRow("5", Team(5), steps);
  } catch (const std::exception& e) {
    std::cerr << "nmpc_tables: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
