#include "coopmmr/nmpc/controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <numbers>
#include <unordered_map>

#include "coopmmr/nmpc/obstacle_clearance.hpp"
#include "coopmmr/robot/kinematics.hpp"

namespace coopmmr::nmpc {

namespace {

// Every program tried for a horizon shares its cap; a later try gets what is
// left, at least this share of it.
constexpr double kLeastShareOfCap = 0.05;
// Where no backup could run, the first program leaves this share of the cap
// to each fallback it would leave to try (its set-up and 5 % floor).
constexpr double kFallbackShareOfCap = 0.1;

// A start that breaks the program's rows by more than this is broken
// (paper_sim's warm starts: <= 1e-8 or >= 0.17, nothing between).
constexpr double kBrokenStart = 1e-3;
// Zero inputs integrate to the same state (to rounding): the team stood still.
constexpr double kStoodStill = 1e-9;
// m the object may move over a period and still count as standing (in the
// deadlock it moved 1e-4 m a period).
constexpr double kMovedLittle = 1e-3;
// Where the last executed plan ended, to this (largest coordinate
// difference): the closed loop hands back the plan's step T_e integrated by
// its own RK4.
constexpr double kSameState = 1e-3;
// How far a horizon may start from where Prepare assumed, and its
// obstacles be from their predictions, for its plan to count as prepared.
constexpr double kAsPredicted = 1e-6;
// How much longer than at the lane-crossing pace the team is allowed for
// getting through a lane (ControllerOptions::lane_gate): it lags the
// reference, and more where it must turn its bases first.
constexpr double kCrossingTimeFactor = 1.5;

// What a plan's programs took of the horizon's cap: solves and set-ups.
double Spent(const HorizonPlan& plan) { return plan.solve.timing.total + plan.setup_seconds; }

std::size_t At(int i) { return static_cast<std::size_t>(i); }

// How far inside a disc an active dynamic row of a plan may leave the team,
// m: the row (r + R)^2 - |c - p|^2 <= 1e-6 (the feasibility tolerance) with
// r + R >= 0.05 m is at most 1e-5 m short.
constexpr double kActiveRowSlack = 1e-5;

}  // namespace

bool ControllerOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (horizon_steps < 1) return fail("horizon_steps must be >= 1");
  if (execute_steps < 1 || execute_steps > horizon_steps) return fail("execute_steps must be in [1, horizon_steps]");
  if (!(feasibility_tolerance > 0)) return fail("feasibility_tolerance must be > 0");
  if (reference_search_window < 1) return fail("reference_search_window must be >= 1");
  if (!(reference_lead >= 0 && reference_lead <= 1)) return fail("reference_lead must be in [0, 1]");
  if (lane_crossing_pace < 1) return fail("lane_crossing_pace must be >= 1");
  if (!(cold_start_max_cpu_time > 0)) return fail("cold_start_max_cpu_time must be > 0");
  if (!(face_prune_distance > 0)) return fail("face_prune_distance must be > 0");
  if (cold_start_max_iterations < 1) return fail("cold_start_max_iterations must be >= 1");
  if (first_plan_gauss_newton_iterations < 0) return fail("first_plan_gauss_newton_iterations must be >= 0");
  if (!(warm_start_barrier > 0)) return fail("warm_start_barrier must be > 0");
  if (!(prepared_guess_barrier > 0)) return fail("prepared_guess_barrier must be > 0");
  if (!(yaw_weight >= 0) || !std::isfinite(yaw_weight) || !(terminal_yaw_weight >= 0) || !std::isfinite(terminal_yaw_weight))
    return fail("yaw_weight and terminal_yaw_weight must be >= 0 and finite");
  if (!yaw_reference.IsValid(error)) return false;
  if (!(pull_weight >= 0) || !std::isfinite(pull_weight)) return fail("pull_weight must be >= 0 and finite");
  if (!(parked_speed >= 0) || !std::isfinite(parked_speed)) return fail("parked_speed must be >= 0 and finite");
  if (!(standing_safe_seconds >= 0) || !std::isfinite(standing_safe_seconds))
    return fail("standing_safe_seconds must be >= 0 and finite");
  if (!(terminal_clear_seconds >= 0) || !std::isfinite(terminal_clear_seconds))
    return fail("terminal_clear_seconds must be >= 0 and finite");
  if (!(prediction_spread >= 0) || !std::isfinite(prediction_spread)) return fail("prediction_spread must be >= 0 and finite");
  if (evaluation_threads < 1) return fail("evaluation_threads must be >= 1");
  if (!(evasive_slack_weight >= 0) || !std::isfinite(evasive_slack_weight))
    return fail("evasive_slack_weight must be >= 0 and finite");
  return solver.IsValid(error);
}

Route Route::Build(std::vector<Vec2> samples, std::vector<geometry::HPolygon> regions, bool ends_in_goal_region) {
  Route route{std::move(samples), std::move(regions), {}, {}};
  const int count = static_cast<int>(route.regions.size());
  // The goal's own region serves the goal sample only: entered earlier (it is
  // often deeper than the last segment's well before the goal), it asked the
  // formation to be where it did not fit and stalled paper_hw 1.6 m short.
  const int walk_end = ends_in_goal_region ? count - 1 : count;
  int r = 0;
  for (const Vec2& p : route.samples) {
    // Leave the current region for the next one where the next holds the
    // sample at least as deeply (the middle of their overlap along the
    // reference), or where the current one no longer holds it at all.
    while (r + 1 < walk_end) {
      const auto& here = route.regions[At(r)];
      const auto& next = route.regions[At(r + 1)];
      const bool here_holds = here.Contains(p, 1e-9), next_holds = next.Contains(p, 1e-9);
      if (here_holds && !(next_holds && next.Clearance(p) >= here.Clearance(p))) break;
      if (!here_holds && !next_holds) {
        // Only where regions meet in a point: take the first later one holding p.
        int later = r + 2;
        while (later < walk_end && !route.regions[At(later)].Contains(p, 1e-9)) ++later;
        if (later < walk_end) r = later;
        break;
      }
      ++r;
    }
    route.sample_region.push_back(r);
  }
  if (ends_in_goal_region && !route.sample_region.empty()) route.sample_region.back() = count - 1;
  return route;
}

std::vector<Face> FacesOf(const geometry::HPolygon& p) {
  std::vector<Face> faces;
  for (int f = 0; f < p.num_faces(); ++f) faces.push_back({p.A().row(f).transpose(), p.b()[f]});
  return faces;
}

NmpcController::NmpcController(const FormationModel& model, Route route, ControllerOptions options,
                               std::unique_ptr<solver::NlpSolver> solver)
    : model_(model), route_(std::move(route)), options_(std::move(options)), solver_(std::move(solver)) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("NmpcController: " + error);
  if (route_.samples.empty() || route_.regions.empty() || route_.sample_region.size() != route_.samples.size())
    throw std::invalid_argument("NmpcController: empty route");
  if (!solver_) throw std::invalid_argument("NmpcController: no solver");
  // After the options are checked, so that their own message comes first.
  patrols_ = PatrolMemory(PatrolMemory::Options{.parked_speed = options_.parked_speed});
}

int NmpcController::NearestSampleFrom(int from, const Vec2& p) const {
  const int last = static_cast<int>(route_.samples.size()) - 1;
  const int end = std::min(last, from + options_.reference_search_window);
  int best = from;
  for (int j = from; j <= end; ++j)
    if ((route_.samples[At(j)] - p).squaredNorm() < (route_.samples[At(best)] - p).squaredNorm()) best = j;
  return best;
}

void NmpcController::UpdateReferenceIndex(const Vec2& p) {
  const int before = nearest_;
  nearest_ = NearestSampleFrom(nearest_, p);
  if (planned_) {
    const int elapsed = last_ ? options_.execute_steps : 1;  // steps since the last plan: its T_e, or one stood
    const int max_lead = static_cast<int>(std::lround(options_.reference_lead * options_.horizon_steps));
    const bool lagging = 2 * (nearest_ - before) < elapsed;
    // A plan ran, the team stayed where it was, and the lead is at its cap:
    // the reference would stand still too, and every next plan could wait one
    // step more for the same end (paper_sim at T_e = T_c from t = 70 s, 3 of
    // 13 real-time runs stood for good). "No new sample reached" instead of
    // "stood" also caught the t = 60-70 s backups there: 3 of 12 were struck.
    const bool stood_after_plan = last_ && (p - planned_from_).norm() < kMovedLittle;
    if (lagging && stood_after_plan && max_lead > 0 && lead_ >= max_lead) standing_lead_ += elapsed;
    else if (!lagging) standing_lead_ = std::max(0, standing_lead_ - elapsed);
    lead_ = lagging ? std::min(max_lead, lead_ + elapsed) : std::max(0, lead_ - elapsed);
  }
  planned_from_ = p;
  planned_ = true;
}

namespace {

// When the moving obstacle `o` as predicted (At: on, or back and forth
// between its turning points) first comes within half_width of the point
// `centre` m along its measured velocity from where it is, if by `until`
// s; else infinity. Its motion is walked leg by leg.
double TimeToBand(const PredictedObstacle& o, double centre, double half_width, double until) {
  const double speed = o.velocity.norm();
  double t = 0.0;
  for (int piece = 0; piece < 1000 && t <= until; ++piece) {  // a piece: from one turn to the next
    const double x = o.Along(t) * speed;
    if (std::abs(centre - x) < half_width) return t;
    const double ahead = (o.VelocityAt(t).dot(o.velocity) > 0 ? 1.0 : -1.0) * (centre - x);
    const double turn = o.After(t).turn_in;
    if (ahead > 0 && t + (ahead - half_width) / speed <= std::min(until, t + turn)) return t + (ahead - half_width) / speed;
    if (!std::isfinite(turn)) break;
    t += turn;
  }
  return solver::kInfinity;
}

}  // namespace

void NmpcController::CrossLanes(const Vec2& p, const std::vector<PredictedObstacle>& obstacles) {
  const int last = static_cast<int>(route_.samples.size()) - 1;
  pace_ = 1;
  gate_ = last;
  const int fast = options_.lane_crossing_pace;
  if (fast <= 1 && !options_.lane_gate) return;
  const int horizon_end = std::min(last, Lambda() + fast * options_.horizon_steps);
  for (const auto& o : obstacles) {
    const double speed = o.velocity.norm();
    if (speed <= options_.parked_speed) continue;
    const Vec2 along = o.velocity / speed;
    const double half_width = formation_reach_ + o.radius + model_.d_safe_dyn;
    auto in_lane = [&](const Vec2& q) {
      const Vec2 off = q - o.position;
      return std::abs(off.x() * along.y() - off.y() * along.x()) < half_width;
    };
    if (in_lane(p)) {  // standing or dawdling here is where it runs into the team
      pace_ = fast;
      continue;
    }
    int in = nearest_;
    while (in <= horizon_end && !in_lane(route_.samples[At(in)])) ++in;
    if (in > horizon_end) continue;
    pace_ = fast;
    if (!options_.lane_gate) continue;
    int out = in;
    while (out < last && in_lane(route_.samples[At(out)])) ++out;
    // Enter only if the team, at the fast pace with room to spare, is out
    // of the lane before the mover as predicted can reach the crossing; one
    // going away still blocks it until it is half a lane width past.
    const double coming = (route_.samples[At((in + out) / 2)] - o.position).dot(along);
    const double team_s = kCrossingTimeFactor * (out - nearest_) * model_.dt / std::max(1, fast);
    if (TimeToBand(o, coming, half_width, team_s) <= team_s) gate_ = std::min(gate_, std::max(nearest_, in - 1));
  }
}

double NmpcController::RemainingReference(int lambda) const {
  double d = 0.0;
  for (std::size_t j = At(lambda) + 1; j < route_.samples.size(); ++j)
    d += (route_.samples[j] - route_.samples[j - 1]).norm();
  return d;
}

std::vector<FormationState> NmpcController::GuessFromRest(const FormationState& x0) const {
  return std::vector<FormationState>(At(options_.horizon_steps + 1), x0);
}

std::vector<int> NmpcController::RegionsByReference(const std::vector<FormationState>& guess) const {
  const int n = options_.horizon_steps;
  const int regions = static_cast<int>(route_.regions.size());
  std::vector<int> chosen(At(n + 1), 0);
  for (int k = 1; k <= n; ++k) {
    const int preferred = route_.sample_region[At(ReferenceSample(k))];
    // The reference's region where the guess fits it, else a route
    // neighbour the guess fits, else the reference's region all the same.
    chosen[At(k)] = preferred;
    for (int c : {preferred, preferred - 1, preferred + 1}) {
      if (c < 0 || c >= regions) continue;
      if (Fits(guess[At(k)], c)) {
        chosen[At(k)] = c;
        break;
      }
    }
  }
  chosen[0] = chosen[1];
  return chosen;
}

bool NmpcController::Fits(const FormationState& s, int r) const {
  return StaticViolation(model_, s, route_.regions[At(r)]) <= options_.feasibility_tolerance;
}

std::vector<int> NmpcController::RegionsPerStep(const std::vector<FormationState>& guess) const {
  const int n = options_.horizon_steps, count = static_cast<int>(route_.regions.size());
  // How far one step may look along the route: consecutive regions can be
  // identical or tiny (the short segments around a dilated corner).
  constexpr int kLookAhead = 4;
  std::vector<int> chosen(At(n + 1), region_now_);
  int r = region_now_;
  if (!Fits(guess[0], r)) {
    // Only a state the controller did not plan (the first one, or one it is
    // handed mid-route) can miss its region: take the nearest region along
    // the route that it fits, later ones first.
    for (int d = 1; d < count; ++d) {
      if (r + d < count && Fits(guess[0], r + d)) { r += d; break; }
      if (r - d >= 0 && Fits(guess[0], r - d)) { r -= d; break; }
    }
  }
  for (int k = 0; k <= n; ++k) {
    for (int next = std::min(count - 1, r + kLookAhead); next > r; --next)
      if (Fits(guess[At(k)], next) && (k == 0 || Fits(guess[At(k - 1)], next) || !Fits(guess[At(k)], r))) {
        r = next;
        break;
      }
    chosen[At(k)] = r;
  }
  return chosen;
}

// A program's multipliers moved by ne steps: rows by their keys, bound
// multipliers by stage (the layout of a stage does not change).
solver::Multipliers NmpcController::ShiftedMultipliers(const HorizonNlp& nlp, const solver::Multipliers& old,
                                                      const std::vector<std::uint64_t>& old_keys, int ne) const {
  solver::Multipliers warm;
  if (old.empty()) return warm;
  const int n = options_.horizon_steps;
  std::unordered_map<std::uint64_t, double> by_key;
  for (std::size_t r = 0; r < old_keys.size() && r < old.constraints.size(); ++r) by_key.emplace(old_keys[r], old.constraints[r]);
  for (std::uint64_t key : nlp.RowKeys()) {
    const auto it = by_key.find(HorizonNlp::ShiftKey(key, ne));
    warm.constraints.push_back(it == by_key.end() ? 0.0 : it->second);
  }
  warm.lower.assign(At(nlp.num_variables()), 0.0);
  warm.upper.assign(At(nlp.num_variables()), 0.0);
  // Only the stages move: the program's own variables after them (slack,
  // pull) differ by program kind, so the last and the next program need not
  // have the same count (an elastic program after a hard one has one more).
  const HorizonLayout& stages = nlp.layout();
  if (old.lower.size() < At(stages.num_variables()) || old.upper.size() < At(stages.num_variables())) return warm;
  const auto stage_end = [&](int k) { return k + 1 <= n ? stages.ObjectIndex(k + 1) : stages.num_variables(); };
  for (int k = 0; k + ne <= n; ++k) {
    const int first = stages.ObjectIndex(k), old_first = stages.ObjectIndex(k + ne);
    const int size = stage_end(k) - first, old_size = stage_end(k + ne) - old_first;
    for (int c = 0; c < std::min(size, old_size); ++c) {
      warm.lower[At(first + c)] = old.lower[At(old_first + c)];
      warm.upper[At(first + c)] = old.upper[At(old_first + c)];
    }
  }
  return warm;
}

std::vector<double> NmpcController::YawReference(const std::vector<FormationState>& guess) const {
  // Indexed by where the guess is, not by time: a time-indexed yaw asks a
  // formation that lags its reference for the yaw of a place it has not
  // reached, and it then waits where that yaw fits (measured: paper_sim's
  // plans stood still for 12 of their 36 steps and rushed the rest).
  std::vector<double> yaws;
  int j = nearest_;  // the guess starts at the object, which the reference may lead
  double near = guess[0].object.yaw;
  for (const FormationState& s : guess) {
    j = NearestSampleFrom(j, s.object.xy());
    const double yaw = route_.sample_yaw[At(j)];
    yaws.push_back(yaw + 2.0 * std::numbers::pi * std::round((near - yaw) / (2.0 * std::numbers::pi)));
    near = yaws.back();
  }
  return yaws;
}

std::vector<PredictedObstacle> NmpcController::WithinReach(const FormationState& x0,
                                                           std::vector<PredictedObstacle> obstacles) const {
  for (PredictedObstacle& o : obstacles) {
    // A moving obstacle this close is the paper's case (stop, or the
    // evasive program): planning closer to where it is predicted to go
    // let a 1 m/s sweeper into a team that kept a reduced margin.
    if (o.velocity.norm() > options_.parked_speed) continue;
    const double nominal = o.radius + model_.d_safe_dyn;
    const double clear = ClearObstacleRadius(model_, x0, o.position, nominal);
    // A parked obstacle that stopped closer than d_safe_dyn keeps the room
    // it has left: the plan may not get closer, but standing is feasible
    // and the team can move on (it otherwise deadlocks every plan: paper_sim's
    // corridor mouth).
    if (clear < nominal) o.radius = std::max(0.0, clear - 1e-4) - model_.d_safe_dyn;
  }
  return obstacles;
}

double NmpcController::KeptDynamicMargin(const std::vector<PredictedObstacle>& measured,
                                         const std::vector<PredictedObstacle>& planned) const {
  double kept = solver::kInfinity;
  for (std::size_t o = 0; o < measured.size(); ++o)
    if (planned[o].radius < measured[o].radius) kept = std::min(kept, planned[o].radius + model_.d_safe_dyn - measured[o].radius);
  return kept;
}

const NmpcController::UnfinishedSolve* NmpcController::Resumed() const {
  // From a prepared guess only its own solve goes on: another one's
  // multipliers and barrier belong to another start.
  if (prepared_guess_) return prepared_start_;
  const UnfinishedSolve* u = last_ ? &last_->unfinished : resting_ ? &*resting_ : nullptr;
  const bool resumable = options_.resume_unfinished_solves && u && !u->motion.states.empty() && u->barrier > 0;
  return resumable ? u : nullptr;
}

HorizonPlan NmpcController::Solve(const FormationState& x0, const std::vector<PredictedObstacle>& obstacles,
                                  const std::vector<FormationState>& states,
                                  const std::vector<std::vector<Eigen::VectorXd>>& inputs,
                                  const std::vector<int>& region_of_step, double prune_distance, double max_cpu_time,
                                  const ProgramKind& kind) {
  const auto start = std::chrono::steady_clock::now();
  const int n = options_.horizon_steps, robots = static_cast<int>(model_.robots.size());
  HorizonPlan plan;
  if (!(max_cpu_time > 0)) return plan;  // no time left for it: not tried
  const int lambda = Lambda();
  plan.reference_index = lambda;
  plan.nearest_index = nearest_;
  plan.reference_pace = pace_;
  plan.lane_gate = gate_ < static_cast<int>(route_.samples.size()) - 1 ? gate_ : -1;
  HorizonData data;
  data.steps = n;
  // Each dynamics row of a plan that runs may be off by the tolerance, and
  // the robots integrate the inputs: campaign seed 200113 ran a joint 1.7e-9
  // rad past its limit, which the verifier counts (to 1e-9).
  data.joint_limit_margin = n * options_.feasibility_tolerance;
  data.initial = x0;
  for (int k = 0; k <= n; ++k) {
    data.reference.push_back(route_.samples[At(ReferenceSample(k))]);
    data.faces.push_back(FacesOf(route_.regions[At(region_of_step[At(k)])]));
  }
  // Pull the plan's end into the next region when the reference is already
  // beyond the plan's last one: tracking alone presses the formation against
  // the face between them, where it may not fit the overlap (paper_sim's
  // door: 0.56 m outside the next region, for ever).
  const int pull_region = region_of_step[At(n)] + 1;
  if (options_.pull_weight > 0 && pull_region < static_cast<int>(route_.regions.size()) &&
      route_.sample_region[At(ReferenceSample(n))] >= pull_region) {
    data.pull_faces = FacesOf(route_.regions[At(pull_region)]);
    data.pull_weight = options_.pull_weight;
  }
  if (!route_.sample_yaw.empty()) data.reference_yaw = YawReference(states);
  data.yaw_weight = options_.yaw_weight;
  data.terminal_yaw_weight = options_.terminal_yaw_weight;
  data.obstacles = obstacles;
  data.reachable_set_steps = options_.guard_executed_part && kind.guard_executed_part ? options_.execute_steps : 0;
  // The escapes: some obstacle kept at its prediction over T_e, not its reach.
  const bool escape = !kind.guard_executed_part ||
                      std::any_of(obstacles.begin(), obstacles.end(), [](const PredictedObstacle& o) { return !o.reach_guarded; });
  data.way_steps = options_.escape_keeps_clear_of_stops && escape ? options_.execute_steps : 0;
  data.prediction_spread = options_.prediction_spread;
  data.standing_safe_seconds = options_.standing_safe_seconds;
  data.standing_safe_step = options_.execute_steps;
  data.terminal_clear_seconds = options_.terminal_clear_seconds;
  data.evaluation_threads = options_.evaluation_threads;
  data.region_of_step = region_of_step;
  data.dynamic_slack_weight = kind.slack_weight;
  data.hard_dynamic_steps = kind.soft_from_start ? 0 : options_.execute_steps;
  std::vector<double> guess = HorizonLayout(model_, n).Pack(states, inputs);
  const std::size_t packed = guess.size();
  if (prune_distance < solver::kInfinity) {
    data.prune_at = guess;
    data.prune_distance = prune_distance;
  }
  HorizonNlp nlp(model_, std::move(data));
  constexpr double kSlackStart = 1.0;  // m^2: room for the guess's intrusions
  if (nlp.slack_index() >= 0) guess.push_back(kSlackStart);
  if (nlp.pull_index() >= 0)
    guess.push_back(std::max(0.0, StaticViolation(model_, states[At(n)], route_.regions[At(pull_region)])) + 1e-3);
  const UnfinishedSolve* resumed = kind.resumes_unfinished ? Resumed() : nullptr;
  // A prepared solve of this very program: its slacks as it left them.
  if (resumed && resumed->point.size() == guess.size())
    std::copy(resumed->point.begin() + static_cast<std::ptrdiff_t>(packed), resumed->point.end(),
              guess.begin() + static_cast<std::ptrdiff_t>(packed));
  nlp.SetInitialPoint(guess);
  plan.num_variables = nlp.num_variables();
  plan.first_region = region_of_step.front();
  plan.pulled = nlp.pull_index() >= 0;
  plan.num_constraints = nlp.num_constraints();
  plan.start_violation = solver::MaxViolation(nlp, guess);
  plan.setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Only the inequality rows decide: the elastic program relaxes the
  // obstacles' rows, not the dynamics a resumed iterate breaks where x0 is
  // the backup's (paper_sim at T_e = T_c: dynamics broken by 0.01-0.34,
  // every row else met, 35 elastic solves in a row out of time).
  if (kind.skip_above_start_violation < solver::kInfinity && nlp.FullViolation(guess) > kind.skip_above_start_violation) {
    plan.skipped_infeasible_start = true;
    return plan;
  }

  solver::SolverOptions solver_options = options_.solver;
  // The budget is the set-up's and the solve's together, so that the
  // horizon's programs end within its cap however many there are.
  solver_options.max_cpu_time = max_cpu_time - plan.setup_seconds;
  if (!(solver_options.max_cpu_time > 0)) return plan;
  if (kind.soft_from_start) solver_options.barrier = options_.elastic_barrier;
  solver::Multipliers warm;
  if (last_) {
    // A prepared solve of this very program goes on at its own barrier (below).
    solver_options.initial_barrier =
        prepared_moved_ ? options_.prepared_guess_barrier : options_.warm_start_barrier;
    solver_options.perturb_after_perturbed =
        solver_options.perturb_after_perturbed || options_.warm_start_perturb_after_perturbed;
    if (options_.warm_start_multipliers)
      warm = ShiftedMultipliers(nlp, last_->multipliers, last_->row_keys, options_.execute_steps);
  } else {
    solver_options.max_iterations = options_.cold_start_max_iterations;
    if (!resumed && !left_start_) solver_options.gauss_newton_iterations = options_.first_plan_gauss_newton_iterations;
  }
  if (resumed) {
    solver_options.initial_barrier = resumed->barrier;
    solver_options.objective_scale = resumed->objective_scale;
    // Its active bounds sit mu / z from them: the default push (1e-6) would
    // move them off the central path it ended on.
    if (resumed->objective_scale > 0) solver_options.bound_push = std::min(solver_options.bound_push, 1e-9);
    // From rest the team stood still since: the same steps, nothing to shift.
    // A prepared solve is of this horizon already.
    const int shift = resumed == prepared_start_ || !last_ ? 0 : options_.execute_steps;
    warm = ShiftedMultipliers(nlp, resumed->multipliers, resumed->row_keys, shift);
  }
  plan.solve = solver_->Solve(nlp, solver_options, warm.empty() ? nullptr : &warm);
  // Only a later warm start reads them.
  if (options_.warm_start_multipliers || preparing_ ||
      (options_.resume_unfinished_solves && plan.solve.status == solver::SolveStatus::kTimeLimit))
    plan.row_keys = nlp.RowKeys();
  // A broken iterate (wrong size, NaN or infinity) is no plan: the robots stop.
  if (plan.solve.x.size() != At(nlp.num_variables()) ||
      !std::all_of(plan.solve.x.begin(), plan.solve.x.end(), [](double v) { return std::isfinite(v); }))
    return plan;
  for (int k = 0; k <= n; ++k) plan.states.push_back(nlp.StateAt(plan.solve.x, k));
  plan.inputs.resize(At(n));
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < robots; ++i) plan.inputs[At(k)].push_back(nlp.InputAt(plan.solve.x, i, k));
  plan.executable = plan.solve.max_violation <= options_.feasibility_tolerance;
  // Pruned rows were far from active at the guess; the plan must hold them too.
  plan.full_region_violation = std::max(0.0, nlp.FullViolation(plan.solve.x));
  if (plan.full_region_violation > options_.feasibility_tolerance) plan.executable = false;
  if (nlp.slack_index() >= 0) plan.predicted_intrusion = plan.solve.x[At(nlp.slack_index())];
  // Every dynamic row relaxed (the elastic program): its rows hold with the
  // slack, so its plan may intrude anywhere, T_e included, unless the slack
  // ended at the tolerance; then it keeps every row of the hard program
  // (campaign seed 200184: an elastic plan "acceptable" at 3.4e-7 with its
  // slack above that ran, and the team was struck while moving).
  if (kind.soft_from_start) {
    plan.executable = plan.executable && plan.predicted_intrusion <= options_.feasibility_tolerance;
    plan.elastic = plan.executable;
  }
  return plan;
}

bool NmpcController::TryInstead(HorizonPlan& plan, HorizonPlan other) {
  // The plan kept carries the other's set-up and solve in its total.
  if (!other.executable) {
    plan.solve.timing.total += Spent(other);  // the first plan's status
    return false;
  }
  other.solve.timing.total += Spent(plan);
  plan = std::move(other);
  return true;
}

std::vector<Eigen::VectorXd> NmpcController::ZeroInputs() const {
  std::vector<Eigen::VectorXd> u;
  for (const auto& r : model_.robots) u.push_back(Eigen::VectorXd::Zero(r.num_inputs()));
  return u;
}

NmpcController::Motion NmpcController::ShiftedByExecuted(const std::vector<FormationState>& states,
                                                         const std::vector<std::vector<Eigen::VectorXd>>& inputs,
                                                         const FormationState& x0) const {
  const int n = options_.horizon_steps, ne = options_.execute_steps;
  Motion m;
  for (int k = 0; k <= n; ++k) m.states.push_back(states[At(std::min(k + ne, n))]);
  m.states[0] = x0;
  for (int k = 0; k < n; ++k) m.inputs.push_back(k + ne < n ? inputs[At(k + ne)] : ZeroInputs());
  return m;
}

bool NmpcController::BackupMayRun(const std::vector<FormationState>& states,
                                  const std::vector<PredictedObstacle>& obstacles, bool executed_part_only) const {
  const int ne = options_.execute_steps, planned = last_->planned_steps - ne;
  if (planned < ne) return false;  // it would run into the standing tail
  // Past the executed T_e, the rest of its planned steps as predicted now: a
  // plan made against older predictions, or an evasive one that intrudes
  // after T_e, is not followed into a mover's path (paper_sim at T_e = T_c:
  // backups took the team into `crossing`'s lane, where it was struck standing).
  const int checked = options_.backup_checks_planned_steps && !executed_part_only ? planned : ne;
  for (int k = 1; k <= checked; ++k)
    for (const PredictedObstacle& o : obstacles) {
      const double t = k * model_.dt;
      // The plan was made against a prediction, and its active rows hold
      // to the solver's tolerance, not exactly.
      const bool clear =
          KeepsClearOf(model_, states[At(k)], RowDisc(o, k), o.ReachGuardsStep(k, ne) ? 0.0 : kActiveRowSlack);
      if (!clear) return false;
      if (k <= ne && !o.reach_guarded && !StopsClear(states[At(k)], o, t)) return false;
    }
  return true;
}

bool NmpcController::StopsClear(const FormationState& s, const PredictedObstacle& o, double t) const {
  if (!options_.escape_backup_keeps_clear_of_stops) return true;
  return KeepsClearOfAll(model_, s, o.OnItsWay(t, model_.d_safe_dyn), kActiveRowSlack);
}

bool NmpcController::StandsClear(const FormationState& s, const std::vector<PredictedObstacle>& obstacles) const {
  if (!(options_.standing_safe_seconds > 0)) return true;
  return KeepsClearOfAll(
      model_, s,
      AlongTheirLines(obstacles, options_.execute_steps * model_.dt + options_.standing_safe_seconds, model_.d_safe_dyn));
}

bool NmpcController::StrikesStanding(const FormationState& x0, const PredictedObstacle& o) const {
  for (int k = 1; k <= options_.horizon_steps; ++k)
    if (!KeepsClearOf(model_, x0, o.Predicted(k * model_.dt, model_.d_safe_dyn, options_.prediction_spread))) return true;
  return false;
}

std::vector<PredictedObstacle> NmpcController::EscapingFrom(const FormationState& x0, std::vector<PredictedObstacle> obstacles,
                                                            bool only_strikers) const {
  for (PredictedObstacle& o : obstacles)
    if (!only_strikers || StrikesStanding(x0, o)) o.reach_guarded = false;
  return obstacles;
}

void NmpcController::RecordExecuted(const HorizonPlan& plan, const std::vector<int>& region_of_step) {
  const int ne = options_.execute_steps;
  for (int k = 0; k < ne; ++k) executed_.push_back({plan.states[At(k)], plan.inputs[At(k)], region_of_step[At(k)]});
  while (static_cast<int>(executed_.size()) > options_.horizon_steps) executed_.pop_front();
  executed_end_ = plan.states[At(ne)];
}

namespace {

// Largest difference of the object's position and every robot coordinate.
double Distance(const FormationState& a, const FormationState& b) {
  double d = (a.object.xy() - b.object.xy()).norm();
  for (std::size_t i = 0; i < a.robots.size() && i < b.robots.size(); ++i)
    d = std::max(d, (a.robots[i] - b.robots[i]).cwiseAbs().maxCoeff());
  return a.robots.size() == b.robots.size() ? d : solver::kInfinity;
}

}  // namespace

bool NmpcController::MeetsObstacleRows(const std::vector<FormationState>& states,
                                       const std::vector<PredictedObstacle>& obstacles) const {
  for (int k = 1; k < static_cast<int>(states.size()); ++k)
    for (const PredictedObstacle& o : obstacles)
      if (!KeepsClearOf(model_, states[At(k)], RowDisc(o, k))) return false;
  return true;
}

ObstacleDisc NmpcController::RowDisc(const PredictedObstacle& o, int k) const {
  return o.StepDisc(k, model_.dt, options_.execute_steps, model_.d_safe_dyn, options_.prediction_spread);
}

bool NmpcController::PreparedHere(const FormationState& x0) const {
  // To the dynamics rows' tolerance the team ends where its plan did.
  return prepared_ && Distance(x0, prepared_->x0) <= kAsPredicted;
}

bool NmpcController::ObstaclesAsPrepared(const std::vector<PredictedObstacle>& measured) const {
  if (!prepared_ || measured.size() != prepared_->obstacles.size()) return false;
  // A mover that kept its velocity is where its prediction had it.
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const PredictedObstacle &m = measured[i], &p = prepared_->obstacles[i];
    if ((m.position - p.position).norm() > kAsPredicted || (m.velocity - p.velocity).norm() > kAsPredicted ||
        m.radius != p.radius || m.reach_guarded != p.reach_guarded)
      return false;
  }
  return true;
}

HorizonPlan NmpcController::Prepare(const std::vector<PredictedObstacle>& measured) {
  prepared_.reset();
  if (!options_.prepare_next_plan || !last_) return {};
  const double executed = options_.execute_steps * model_.dt;
  std::vector<PredictedObstacle> predicted = Foreseen(measured);
  for (PredictedObstacle& o : predicted) o = o.After(executed);
  const FormationState x_next = last_->states[At(options_.execute_steps)];
  // The next Plan as this controller would make it there, from `start`
  // (none: the shifted plan); returns the plan and its copy's regions.
  auto plan_from = [&](std::optional<Prepared> start, std::vector<int>* regions, double cap) {
    NmpcController copy(*this);
    copy.preparing_ = true;
    copy.prepared_ = std::move(start);
    copy.options_.solver.max_cpu_time = cap;
    HorizonPlan plan = copy.Plan(x_next, predicted);
    if (copy.last_) *regions = copy.last_->regions;
    return plan;
  };
  std::vector<int> regions;
  // The whole preparation keeps to one horizon's cap: it must be ready
  // when the T_e it runs beside ends.
  const double cap = options_.solver.max_cpu_time;
  HorizonPlan plan = plan_from(std::nullopt, &regions, cap);
  // The elastic program ran (the shifted plan broke rows): its plan keeps
  // every row of the hard program, which the next Plan would not solve
  // from it. Solve that here, from that plan.
  if (plan.executable && plan.elastic && !regions.empty() && cap - Spent(plan) > kLeastShareOfCap * cap) {
    const UnfinishedSolve guess{{plan.states, plan.inputs}, {}, {}, 0.0, {}, 0.0};
    HorizonPlan hard = plan_from(Prepared{x_next, predicted, guess, regions}, &regions, cap - Spent(plan));
    hard.solve.timing.total += Spent(plan);
    plan = std::move(hard);
  }
  // Only the hard program's own solution: a fallback's plan is of another
  // program, and its barrier and multipliers would start the hard one wrong.
  const bool hard = plan.executable && !plan.backup && !plan.evasive && !plan.elastic && plan.solve.converged() &&
                    !regions.empty();
  if (!hard) return plan;
  // A backend that reports no barrier (Ipopt) cannot go on from it: its
  // motion is then only the guess.
  UnfinishedSolve solve{{plan.states, plan.inputs}, {}, {}, 0.0, {}, 0.0};
  if (plan.solve.barrier > 0 && !plan.row_keys.empty())
    solve = UnfinishedSolve{solve.motion, plan.solve.multipliers, plan.row_keys, plan.solve.barrier, plan.solve.x,
                            plan.solve.objective_scale};
  prepared_ = Prepared{x_next, std::move(predicted), std::move(solve), std::move(regions)};
  return plan;
}

bool NmpcController::AtExecutedEnd(const FormationState& x0) const {
  return !executed_.empty() && Distance(x0, executed_end_) <= kSameState;
}

bool NmpcController::RetreatGuess(const FormationState& x0, Motion& motion, std::vector<int>& regions) const {
  if (!AtExecutedEnd(x0)) return false;
  const int n = options_.horizon_steps, back = std::min(n, static_cast<int>(executed_.size()));
  motion = {{x0}, {}};
  regions.assign(1, executed_.back().region);
  for (int j = 0; j < n; ++j) {
    if (j < back) {
      const ExecutedStep& step = executed_[executed_.size() - 1 - At(j)];
      std::vector<Eigen::VectorXd> reversed;
      for (const Eigen::VectorXd& u : step.inputs) reversed.push_back(-u);
      motion.inputs.push_back(std::move(reversed));
      motion.states.push_back(step.from);
      regions.push_back(step.region);
    } else {
      motion.inputs.push_back(ZeroInputs());
      motion.states.push_back(motion.states.back());
      regions.push_back(regions.back());
    }
  }
  return true;
}

HorizonPlan NmpcController::SolveHardOrElastic(const FormationState& x0, const std::vector<PredictedObstacle>& obstacles,
                                               const std::vector<FormationState>& states,
                                               const std::vector<std::vector<Eigen::VectorXd>>& inputs,
                                               const std::vector<int>& region_of_step, double prune_distance, double cap) {
  const bool elastic_allowed =
      last_ && !obstacles.empty() && options_.elastic_when_start_breaks_rows && options_.evasive_slack_weight > 0;
  if (!elastic_allowed) return Solve(x0, obstacles, states, inputs, region_of_step, prune_distance, cap);
  HorizonPlan hard =
      Solve(x0, obstacles, states, inputs, region_of_step, prune_distance, cap, {.skip_above_start_violation = kBrokenStart});
  if (!hard.skipped_infeasible_start) return hard;
  const double elastic_prune = options_.prune_elastic_program ? prune_distance : solver::kInfinity;
  HorizonPlan elastic = Solve(x0, obstacles, states, inputs, region_of_step, elastic_prune, cap - hard.setup_seconds,
                              {.slack_weight = options_.evasive_slack_weight, .soft_from_start = true});
  elastic.solve.timing.total += hard.setup_seconds;
  if (elastic.executable) return elastic;
  const double spent = Spent(elastic);
  // Out of time: the hard program would get the least share, which alone
  // broke the 0.25 s period at T_e = T_c on paper_sim (243 of 501 horizons);
  // the caller's backup rules take a timed-out plan as they take the hard one's
  // (Solve left it not executable).
  if (elastic.solve.status == solver::SolveStatus::kTimeLimit || cap - spent <= kLeastShareOfCap * cap) return elastic;
  hard = Solve(x0, obstacles, states, inputs, region_of_step, prune_distance, cap - spent);
  hard.solve.timing.total += spent;
  return hard;
}

NmpcController::Fallbacks NmpcController::FallbacksAt(const FormationState& x0,
                                                     const std::vector<PredictedObstacle>& obstacles,
                                                     const Motion& backup) const {
  const int ne = options_.execute_steps;
  const bool evasive = !obstacles.empty() && options_.evasive_slack_weight > 0;
  Fallbacks f;
  // Where the team ends the backup it stands if the next plan fails too.
  const bool ends_clear = last_ && options_.backup_from_remainder && StandsClear(backup.states[At(ne)], obstacles);
  f.backup_may_run = ends_clear && BackupMayRun(backup.states, obstacles);
  f.evasive_backup_may_run = ends_clear && !f.backup_may_run && evasive &&
                             BackupMayRun(backup.states, obstacles, /*executed_part_only=*/true);
  // Standing would be struck and nothing runs that keeps clear of the
  // reach: the escapes, which keep clear of the predictions only. The last
  // plan's next T_e is one that needs no solve (what a robot still holding
  // that plan does when the next one is late). They give up the reach guard
  // first against the obstacles that would strike the standing team only,
  // then against all: one that keeps clear of every prediction ran into a
  // patrol turning at its lane's end that would not have struck the team
  // (campaign seed 200044).
  if (!f.backup_may_run && evasive && options_.escape_when_standing_is_struck) f.from_strikers = EscapingFrom(x0, obstacles, true);
  auto striker = [](const PredictedObstacle& o) { return !o.reach_guarded; };
  f.escape_allowed = std::any_of(f.from_strikers.begin(), f.from_strikers.end(), striker);
  f.strikers_only_differ = !std::all_of(f.from_strikers.begin(), f.from_strikers.end(), striker);
  f.strict_escape_backup = f.escape_allowed && ends_clear && BackupMayRun(backup.states, f.from_strikers);
  f.escape_backup_may_run = f.strict_escape_backup || (f.escape_allowed && ends_clear && f.strikers_only_differ &&
                                                       BackupMayRun(backup.states, EscapingFrom(x0, obstacles, false)));
  // The programs left to try after a first solve out of time, in Plan's
  // order: none where a motion runs without a solve, nor from rest unless
  // standing is struck (the team stands, which is those programs' start).
  const bool without_a_solve = f.backup_may_run || f.evasive_backup_may_run || f.escape_backup_may_run;
  const bool retreat = options_.retreat_when_standing_is_struck && AtExecutedEnd(x0);
  if (without_a_solve || !evasive || (!last_ && !f.escape_allowed)) f.programs_after_timeout = 0;
  else if (!f.escape_allowed) f.programs_after_timeout = 1;
  else f.programs_after_timeout = 1 + (retreat ? 1 : 0) + 1 + (f.strikers_only_differ ? 1 : 0);
  return f;
}

std::vector<PredictedObstacle> NmpcController::Foreseen(const std::vector<PredictedObstacle>& measurement) {
  if (!options_.learn_patrols) return measurement;
  patrols_.Observe(measurement);
  return patrols_.Foresee(measurement);
}

HorizonPlan NmpcController::Plan(const FormationState& x0, const std::vector<PredictedObstacle>& measurement) {
  const std::vector<PredictedObstacle> measured = Foreseen(measurement);
  const std::vector<PredictedObstacle> obstacles = WithinReach(x0, measured);
  const int n = options_.horizon_steps, ne = options_.execute_steps;
  UpdateReferenceIndex(x0.object.xy());
  const bool lane_rules = options_.lane_crossing_pace > 1 || options_.lane_gate;
  if (lane_rules && formation_reach_ < 0) formation_reach_ = MakeRigidFormation(model_, x0).Radius();
  CrossLanes(x0.object.xy(), measured);  // a far mover's lane is still ahead
  if (route_.sample_yaw.empty() && (options_.yaw_weight > 0 || options_.terminal_yaw_weight > 0))
    route_.sample_yaw = FittingYaws(MakeRigidFormation(model_, x0), route_.samples, route_.regions, route_.sample_region,
                                    x0.object.yaw, model_.dt, options_.yaw_reference);

  // Starting guess: the last plan shifted by T_e (also the backup), or
  // standing still (see GuessFromRest); the reference enters through the
  // cost. After a backup, the solve that ran out of time goes on from its
  // last iterate rather than from the plan it could not improve in time.
  Motion backup, guess;
  // Where a mover turned or stopped, the prepared plan is still the guess
  // if it meets the obstacle rows as measured now: it plans the last T_e
  // where the shifted plan stands still (reproducible runs of 9 scenarios:
  // 12.9 s against 29.2 s of solves in such horizons; hairpin_patrol alone
  // was dearer, 2.9 against 0.4 s). Its solve is of another program. Where
  // it meets the new prediction (corridor_mouth_parked: the cart parked on
  // the prepared way) that start cost 4.5 s of fallbacks against 0.45 s.
  const bool matched = ObstaclesAsPrepared(measured);
  const bool prepared_here = PreparedHere(x0) && (matched || MeetsObstacleRows(prepared_->solve.motion.states, obstacles));
  const bool prepared = prepared_here && matched;
  if (last_) backup = ShiftedByExecuted(last_->states, last_->inputs, x0);
  if (prepared_here) {
    guess = prepared_->solve.motion;
    guess.states[0] = x0;
  } else if (last_) {
    const Motion& unfinished = last_->unfinished.motion;
    guess = unfinished.states.empty() ? backup : ShiftedByExecuted(unfinished.states, unfinished.inputs, x0);
  } else if (resting_ && Distance(resting_->motion.states[0], x0) <= kStoodStill) {
    guess = resting_->motion;  // a plan from rest out of time, the team standing since
    guess.states[0] = x0;
  } else {
    resting_.reset();
    guess.states = GuessFromRest(x0);
    guess.states[0] = x0;
    guess.inputs.assign(At(n), ZeroInputs());
  }
  const std::vector<FormationState>& states = guess.states;
  const std::vector<std::vector<Eigen::VectorXd>>& inputs = guess.inputs;
  std::vector<int> region_of_step = prepared_here ? prepared_->regions : RegionsPerStep(states);
  // A cold start moves far from its guess: keep every face then.
  const double prune = last_ ? options_.face_prune_distance : solver::kInfinity;
  // Every program tried for this horizon shares its cap (the next plan must
  // be ready when T_e ends); a later try gets what is left, at least 5 %.
  const double cap = last_ ? options_.solver.max_cpu_time : options_.cold_start_max_cpu_time;
  // Where nothing could run without a solve, the fallbacks that follow a
  // failed one came, each with its set-up and 5 % floor, on top of a solve
  // that had used the whole cap (paper_sim at T_e = T_c: 0.26-0.35 s a
  // period): the first solve leaves each its share, and each leaves the
  // later ones theirs.
  const Fallbacks fallbacks = FallbacksAt(x0, obstacles, backup);
  int fallbacks_left = fallbacks.programs_after_timeout;
  const double share = kFallbackShareOfCap * cap;
  // A prepared motion without a solve's multipliers (Prepare's from an
  // elastic plan) is only the guess.
  prepared_guess_ = prepared_here;
  prepared_moved_ = prepared_here && !matched;
  prepared_start_ = prepared && prepared_->solve.barrier > 0 ? &prepared_->solve : nullptr;
  HorizonPlan plan = SolveHardOrElastic(x0, obstacles, states, inputs, region_of_step, prune, cap - fallbacks_left * share);
  prepared_guess_ = prepared_moved_ = false;
  prepared_start_ = nullptr;
  prepared_.reset();  // guess and region_of_step are copies
  plan.prepared = prepared;
  auto remaining = [&] { return cap - Spent(plan); };
  // A later program's budget: what is left less the shares of those after
  // it. Below the floor it is not tried (Solve returns at once): the floor
  // granted regardless took plans from rest at paper_sim's upper_room strike
  // to 0.26 s at T_e = T_c, four programs past the cap.
  auto time_left = [&] {
    fallbacks_left = std::max(0, fallbacks_left - 1);
    const double floor = kLeastShareOfCap * cap, left = remaining();
    return left < floor ? 0.0 : std::max(floor, left - fallbacks_left * share);
  };
  // Every use below is for a plan that may not run, so the fallbacks' own
  // flags serve as they are.
  const bool backup_may_run = fallbacks.backup_may_run, escape_backup_may_run = fallbacks.escape_backup_may_run;
  const bool escape_allowed = fallbacks.escape_allowed, strict_escape_backup = fallbacks.strict_escape_backup;
  // Spent is spent however the solve ended: a failed restoration at the cap
  // left 5 % each to three more programs, whose set-up alone (all faces,
  // 10^4 rows on paper_sim) took the horizon to 0.34 s at T_e = T_c.
  const bool cap_spent = remaining() <= kLeastShareOfCap * cap;
  // A solve stopped by its cap with a whole iterate to go on from, and that iterate.
  auto out_of_time = [&] { return plan.solve.status == solver::SolveStatus::kTimeLimit && plan.states.size() == At(n + 1); };
  auto unfinished_of = [&] {
    return UnfinishedSolve{{plan.states, plan.inputs}, plan.solve.multipliers, plan.row_keys, plan.solve.barrier, {}, 0.0};
  };
  // Out of time, a backup refused only for its steps after T_e is the
  // evasive program's own start, its executed part kept clear of every
  // reach: with the 5 % floor that program executed that start after 0
  // iterations, 0.25-0.30 s into the period, 34 periods of paper_sim at
  // T_e = T_c, each next solve restarting from it rather than going on.
  const bool no_time_left = out_of_time() || cap_spent;
  const bool evasive_backup_may_run = fallbacks.evasive_backup_may_run && no_time_left;
  // Out of time with a backup at hand: the other programs would get only the
  // 5 % floor each, and at T_e = T_c that floor alone breaks the period.
  const bool backup_ready = evasive_backup_may_run || ((backup_may_run || escape_backup_may_run) &&
                                                       (plan.solve.status == solver::SolveStatus::kTimeLimit || cap_spent));
  // Likewise a plan from rest out of time, where standing is not struck
  // (it goes on next period, ControllerOptions::resume_unfinished_solves):
  // the other programs, each with its 5 % floor and set-up, took 22 such
  // periods to 0.26-0.28 s at T_e = T_c on paper_sim. From rest their
  // starts are standing still, which the team does anyway.
  const bool rest_out_of_time = !last_ && !escape_allowed && no_time_left;
  const bool other_programs = !backup_ready && !rest_out_of_time;
  const double kept_margin = KeptDynamicMargin(measured, obstacles);
  // The hard program again from the same guess (with all faces, or in the
  // reference's regions) cannot finish in the 5 % floor where its first
  // solve used up the time.
  const bool hard_again = other_programs && !no_time_left;
  if (!plan.executable && hard_again && plan.full_region_violation > options_.feasibility_tolerance &&
      prune < solver::kInfinity) {
    const double first_time = Spent(plan);
    if (const double again = time_left(); again > 0) {
      plan = Solve(x0, obstacles, states, inputs, region_of_step, solver::kInfinity, again);
      plan.resolved_with_all_faces = true;
      plan.solve.timing.total += first_time;
    }
  }
  if (!plan.executable && hard_again && !obstacles.empty()) {
    // Another structure before giving up on a hard plan near a dynamic
    // obstacle: the steps in the regions of their reference samples, which
    // lets later steps be where the guess is not yet (a way past or away
    // the plan-following regions do not offer). It cannot make standing
    // feasible, so it is only the second try. Not measured to help on its
    // own: the 1 m/s sweeper it was written for needed the reachable-set
    // guard (HorizonData::reachable_set_steps).
    const std::vector<int> by_reference = RegionsByReference(states);
    if (by_reference != region_of_step && TryInstead(plan, Solve(x0, obstacles, states, inputs, by_reference, solver::kInfinity, time_left())))
      region_of_step = by_reference;
  }
  if (!plan.executable && other_programs && !obstacles.empty() && options_.evasive_slack_weight > 0 &&
      TryInstead(plan, Solve(x0, obstacles, states, inputs, region_of_step, solver::kInfinity, time_left(),
                             {.slack_weight = options_.evasive_slack_weight})))
    plan.evasive = true;
  // Back the way the team came, every guard kept: before the escapes, which
  // give one up. Only where the way back is clear at the start: a mover
  // coming down a lane the team crossed blocks it, and from such a start the
  // solve is one from rest (seed 200046: start violation 1.27-1.38, 314-421
  // iterations, infeasible every time).
  Motion retreat;
  std::vector<int> retreat_regions;
  if (!plan.executable && other_programs && escape_allowed && options_.retreat_when_standing_is_struck &&
      RetreatGuess(x0, retreat, retreat_regions) &&
      TryInstead(plan, Solve(x0, obstacles, retreat.states, retreat.inputs, retreat_regions, solver::kInfinity, time_left(),
                             {.slack_weight = options_.evasive_slack_weight,
                              .skip_above_start_violation = kBrokenStart,
                              .resumes_unfinished = false}))) {
    plan.evasive = plan.retreat = true;
    region_of_step = retreat_regions;
  }
  // The escape program from the strikers keeps every other obstacle's reach
  // over T_e; without strict_escape_backup's motion at hand it is tried
  // before the one that keeps clear of the predictions only.
  if (!plan.executable && other_programs && escape_allowed && !strict_escape_backup &&
      TryInstead(plan, Solve(x0, fallbacks.from_strikers, states, inputs, region_of_step, solver::kInfinity, time_left(),
                             {.slack_weight = options_.evasive_slack_weight})))
    plan.evasive = plan.escape = true;
  if (!plan.executable && other_programs && escape_allowed && !strict_escape_backup && fallbacks.strikers_only_differ &&
      TryInstead(plan, Solve(x0, obstacles, states, inputs, region_of_step, solver::kInfinity, time_left(),
                             {.slack_weight = options_.evasive_slack_weight, .guard_executed_part = false})))
    plan.evasive = plan.escape = true;
  // After a plan that may not run, the next starts from rest. Retrying the
  // same warm start first (with the cold-start caps) was tried: at
  // paper_sim's corridor mouth it settled into a plan that never moved.
  plan.kept_dynamic_margin = kept_margin;
  int planned_steps = n;
  UnfinishedSolve unfinished;
  if (!plan.executable && (backup_may_run || evasive_backup_may_run || escape_backup_may_run)) {
    if (out_of_time()) unfinished = unfinished_of();
    plan.executable = plan.backup = true;
    plan.evasive = !backup_may_run && evasive_backup_may_run;
    plan.escape = !backup_may_run && !evasive_backup_may_run;
    plan.backup_violation = last_->max_violation;
    plan.states = backup.states;
    plan.inputs = backup.inputs;
    region_of_step = RegionsPerStep(backup.states);
    plan.first_region = region_of_step.front();
    plan.row_keys.clear();
    planned_steps = last_->planned_steps - ne;
  }
  resting_.reset();
  if (plan.executable) {
    region_now_ = region_of_step[At(ne)];
    left_start_ = true;
    if (options_.retreat_when_standing_is_struck) RecordExecuted(plan, region_of_step);
    last_ = std::make_shared<const LastPlan>(
        LastPlan{plan.states, plan.inputs, region_of_step, plan.row_keys,
                 options_.warm_start_multipliers && !plan.backup ? plan.solve.multipliers : solver::Multipliers{},
                 planned_steps, plan.ExecutedViolation(), std::move(unfinished)});
    return plan;
  }
  // A plan from rest out of time goes on next period from where it stopped
  // while the team stands (with a cap of one period: every solve stays
  // within it, at the price of standing the periods it takes).
  if (!last_ && options_.resume_unfinished_solves && out_of_time()) resting_ = unfinished_of();
  last_.reset();
  return plan;
}

}  // namespace coopmmr::nmpc
