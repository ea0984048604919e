#pragma once
// The receding-horizon planner: from the measured state and the obstacles
// seen now, set up one horizon (reference window, region per step,
// predictions), start it from the last plan shifted by T_e (or from the
// reference), solve, and say whether the plan may be executed.

#include <algorithm>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coopmmr/geometry/hpolygon.hpp"
#include "coopmmr/nmpc/formation_model.hpp"
#include "coopmmr/nmpc/horizon_nlp.hpp"
#include "coopmmr/nmpc/patrol_memory.hpp"
#include "coopmmr/solver/nlp_solver.hpp"
#include "coopmmr/nmpc/static_discs.hpp"
#include "coopmmr/nmpc/yaw_reference.hpp"

namespace coopmmr::nmpc {

struct ControllerOptions {
  int horizon_steps = 36;  ///< N_h = T_h / dt. Default 36.
  int execute_steps = 12;  ///< T_e / dt, executed of each plan. Default 12.
  /// Its max_cpu_time caps a warm-started horizon: every program tried for
  /// it, set-ups included, ends within it (a solver may overrun its last
  /// iteration's pace).
  solver::SolverOptions solver;
  /// Time cap for a plan made from rest (the first one, and the one after a
  /// failure): the robots stand still meanwhile, so it may exceed T_e.
  /// Default 30 s.
  double cold_start_max_cpu_time = 30.0;
  /// Iteration cap for such a plan. Default 500.
  int cold_start_max_iterations = 500;
  /// The run's first plan (nothing executed yet) takes its first
  /// iterations with the objective's Hessian alone
  /// (SolverOptions::gauss_newton_iterations; not where it goes on from a
  /// first plan out of time). From the standing start the exact Hessian is
  /// indefinite and the terminal weight steep: paper_sim's first plan took
  /// 95 iterations (0.49 s), 38 (0.17 s) with 10 such, to the same cost; on
  /// 95 random rooms 44.5 against 33.9 iterations on average (80 fewer, 10
  /// more). Plans from rest after a failure keep exact Hessians: a mover is
  /// close then and its rows' curvature matters (with it dropped there too,
  /// 12 of 100 rooms were struck against 9 and 10; bench/README.md "Stop 46").
  /// Default 10.
  int first_plan_gauss_newton_iterations = 10;
  /// Starting barrier parameter of a warm-started solve (the cold start
  /// keeps solver.initial_barrier); our solver raises it to the start's
  /// constraint violation (at most 0.1). Ipopt's adaptive rule ignores it.
  /// Default 1e-2. Lower is faster and worse: with shifted multipliers,
  /// compare.yaml took 17.1 iterations per horizon at 1e-2, 14.3 at 1e-4,
  /// 11.2 at 1e-5, but at 1e-5 maze's and paper_sim's formations stood still
  /// for good (a standing plan, shifted, is a local optimum a low barrier
  /// never leaves).
  double warm_start_barrier = 1e-2;
  /// The same where the guess is the prepared motion but the obstacles are
  /// not as prepared (a mover turned or stopped; the motion still meets
  /// their rows, see Plan): that motion is an optimum of a neighbouring
  /// program, not a shifted plan, so the standing optimum above is not its
  /// risk. Measured (one run each, bench/README.md "Stop 47"): paper_sim's
  /// t = 21 s horizon took 79 / 68 / 71 / 66 / 35 iterations at 1e-2 / 3e-3 /
  /// 1e-3 / 3e-4 / 1e-4, 0.270 -> 0.230 s at 3e-4, and corridor_mouth_parked's
  /// t = 36 s one 94 -> 72 (0.326 -> 0.247 s); at 1e-4 paper_sim arrived 24 s
  /// later (another plan at t = 21 s). Default 3e-4; warm_start_barrier
  /// gives the old rule.
  double prepared_guess_barrier = 3e-4;
  /// Warm-started solves take SolverOptions::perturb_after_perturbed (after
  /// an iteration that needed a Hessian perturbation, the next starts from
  /// it instead of first factorising unperturbed); plans from rest keep
  /// solver.perturb_after_perturbed. Default true. Paired on the same
  /// programs (bench/solver_ab textbook_inertia, A and B swapped): paper_sim
  /// 207.5 -> 143.9 factorisations and 0.609 -> 0.485 s per program, 3 more
  /// of its 47 programs converged and none fewer; compare 0.037 -> 0.032 s,
  /// hairpin_five 0.114 -> 0.103 s. Off for plans from rest, where it once
  /// took a plan past a test's 150-iteration cap (bench/README.md, stop 27).
  bool warm_start_perturb_after_perturbed = true;
  /// Threads evaluating the NLP's derivatives (HorizonData). Default 2.
  int evaluation_threads = 2;
  /// Start a warm solve from the last plan's multipliers shifted by T_e
  /// (rows matched by HorizonNlp::RowKeys) rather than from least-squares
  /// estimates. Backends that cannot take them ignore this. Default false:
  /// it pays only with a low warm_start_barrier (see there).
  bool warm_start_multipliers = false;
  /// While a backup runs after a solve that ran out of time, the next solve
  /// goes on from that solve's last iterate with its multipliers (shifted by
  /// T_e) and its barrier parameter, where otherwise it starts at
  /// warm_start_barrier with least-squares multipliers and redoes the same
  /// first iterations each period. Likewise a plan from rest out of time
  /// (cold_start_max_cpu_time) goes on, unshifted, next period while the
  /// team still stands where it started, instead of starting from rest
  /// again: with the cold cap at one period every solve keeps to it, and the
  /// team stands the periods the plan takes. Backends that report no barrier
  /// (Ipopt) start afresh. Default true.
  bool resume_unfinished_solves = true;
  /// Advanced-step NMPC (Zavala & Biegler 2009): NmpcController::Prepare
  /// solves the next horizon's program while the plan just made executes
  /// its T_e, for where that plan ends and the obstacles as predicted then.
  /// A Plan that starts there and measures every obstacle as predicted (to
  /// 1e-6) goes on from that solution, its multipliers and its barrier, so
  /// its latency is the NLP's set-up and a few iterations; any other Plan
  /// is made as without it. Default true.
  bool prepare_next_plan = true;
  /// Predict a mover seen to turn back along its line as a patrol: where it
  /// heads for a point it turned at before, it turns there again, and
  /// between two such points it goes back and forth (PatrolMemory, from the
  /// measurements at horizon starts; PredictedObstacle::turn_in, leg). The
  /// rows after T_e, the prepared plan's obstacles and the lane gate take
  /// it; the executed T_e keeps to the obstacles' whole reach either way.
  /// Measured on campaign seeds 200001..200100 (bench/README.md "Stop 48"):
  /// 84 reached / 5 failed safely / 11 struck against the default's
  /// 86 / 5 / 9; with lane_gate and pace 2, 76 / 19 / 5 against 81 / 14 / 5.
  /// The far end of a patrol is known only once it turned there, and the
  /// measured velocity shows a turn one T_e after it: the strikes come from
  /// teams cornered in a lane, not from turns the prediction missed.
  /// Default false (the paper's constant velocity throughout).
  bool learn_patrols = false;
  /// Inequalities (region faces, wedges, dynamic obstacles) with at least
  /// this slack at the warm start are left out of its NLP; the solution is
  /// then checked against all of them and solved again in full if it breaks
  /// one. Default 0.5 (m for faces and wedges, m^2 for the squared distance
  /// rows of dynamic obstacles).
  double face_prune_distance = 0.5;
  /// A plan is executed only when its largest constraint or bound
  /// violation is at most this. Default 1e-6.
  double feasibility_tolerance = 1e-6;
  /// How far ahead of the last reference index the nearest one is looked
  /// for (keeps the index monotone on routes that pass near themselves).
  /// Default 80 samples.
  int reference_search_window = 80;
  /// How far the horizon's reference p_r(lambda + k) may run ahead of the
  /// sample nearest the object, as a fraction of horizon_steps, for a team
  /// that lags it. After each plan the lead grows by the steps elapsed (T_e
  /// after a plan that ran, one dt after a stop) if the object covered less
  /// than half as many samples, and otherwise shrinks by them; lambda is the
  /// nearest sample plus the lead. 0 is the paper's lambda (the nearest
  /// sample). Why: a plan that stands now and moves later ends where the
  /// plan before it ended; at T_e = T_c only its standing first step runs,
  /// and the team stands for good while every solve says "solved"
  /// (paper_sim at T_e = T_c from t = 76 s; docs/algorithms.md section 11).
  /// Past the cap, while plans run and the team stands (moves less than
  /// 1 mm a period), the reference goes on by the steps elapsed: at a fixed
  /// lambda every plan can wait one step more for the same end (3 of 13
  /// real-time paper_sim runs at T_e = T_c stood for good from t = 70 s; 0 of
  /// 12 with it, bench/README.md "Stop 34"). Default 0.25 (9 steps on a
  /// 36-step horizon); 0 is the paper's lambda, with neither.
  double reference_lead = 0.25;
  /// Reference samples per step while the formation is in a mover's lane
  /// or its reference enters one within the horizon: the band about the
  /// line a mover (faster than parked_speed) walks along, as wide as the
  /// formation's reach plus the mover's radius and d_safe_dyn. A team that
  /// stands or dawdles in a lane is where a patrol runs into it; with the
  /// movers' futures known, 6 of the 8 strikes of a 100-run campaign have no
  /// timing along their route at v_op that clears them, and 4 of those have
  /// one at the bases' top speed (stress route-timing). 2 asks for twice
  /// v_op there. Measured at 2 on 100 campaign seeds: as many strikes as
  /// with 1, in other runs (a team hurrying into a lane as a patrol comes
  /// back; bench/README.md "Stop 44"). Default 1 (the reference's pace
  /// everywhere). Must be >= 1.
  int lane_crossing_pace = 1;
  /// Holds the reference short of a mover's lane (as lane_crossing_pace
  /// defines it) that the team, at lane_crossing_pace and 1.5 times the
  /// time that takes, would not be out of before the mover, going on at
  /// its measured velocity, reaches the crossing. A mover going away opens
  /// the gate (a patrol turning back at once is not foreseen). The team
  /// waits outside the lane instead of being caught in it. Measured with
  /// pace 2 on 122 campaign seeds: 7 strikes against 10, but 6 runs stood
  /// at the gate until max_time (three patrols leave no opening). On 40
  /// fresh depot-map trips (seeds 600001..600040, pace 2): 6 strikes against
  /// the default's 4 (bench/README.md "Stop 48"). Default false.
  bool lane_gate = false;
  /// When a plan may not run and dynamic obstacles are about, the evasive
  /// program is tried before the robots stop: the dynamic rows beyond the
  /// executed T_e are softened by a slack with this weight per m^2 of
  /// predicted intrusion (HorizonData::dynamic_slack_weight); every static,
  /// grasp, limit row and the dynamic rows over T_e stay hard, so what is
  /// executed keeps every guarantee. It serves where every hard plan is
  /// infeasible because an obstacle (predicted at constant velocity) would
  /// reach the formation late in the horizon whatever it does: standing
  /// still there let it walk into the formation. Default 1e6; 0 stops at
  /// once (the paper's policy). Must be >= 0.
  double evasive_slack_weight = 1e6;
  /// Tracking of the object yaw reference (Route::sample_yaw, FittingYaws:
  /// the yaw at which the formation fits the regions ahead), per rad^2 and
  /// step. 0 leaves the yaw free, as in the paper. Default 1.
  double yaw_weight = 1.0;
  /// The same at the horizon's last step. Default 1000.
  double terminal_yaw_weight = 1000.0;
  YawReferenceOptions yaw_reference;
  /// Weight per m of violation of the pull into the next region
  /// (HorizonData::pull_faces), applied when the reference at the horizon's
  /// end is beyond the plan's last region. It must outweigh the terminal
  /// tracking's gradient (2 W_N |e|, 1e5 for 0.5 m with the paper's W_N).
  /// 0 turns the pull off. Default 1e6.
  double pull_weight = 1e6;
  /// A dynamic obstacle measured slower than this (m/s) that is already
  /// nearer than d_safe_dyn is planned against with the room it has left
  /// (WithinReach); a faster one keeps the full margin (the plan then fails
  /// and the robots stop, as in the paper). Default 0.02.
  double parked_speed = 0.02;
  /// Over the executed T_e, keep clear of every place a dynamic obstacle
  /// can reach at its measured speed (HorizonData::reachable_set_steps)
  /// rather than of its constant-velocity prediction only: the executed
  /// part then holds whatever the obstacle turns to or stops. Default true.
  bool guard_executed_part = true;
  /// After the executed part, each obstacle's constant-velocity prediction
  /// keeps a margin growing by this fraction of its measured speed per s
  /// (HorizonData::prediction_spread): 0.5 covers turns of up to 29 degrees
  /// and slowing to half speed. Default 0 (the paper's prediction): on 40
  /// random runs (seeds 300001..300040, bench/stress campaign) 0.5 reached
  /// 36 where 0 reached 34, but it grows with the obstacle's speed and the
  /// horizon: compare's 1 m/s sprinter gets 4.5 m more at T_h = 9 s, every
  /// plan near its sweep fails, and the team never arrives
  /// (FailurePaths.ADynamicObstacleFasterThanTheRobotsIsWaitedFor).
  double prediction_spread = 0.0;
  /// S > 0: every plan ends its executed T_e where the formation, standing,
  /// keeps clear of everywhere along each obstacle's line of motion it can
  /// be until S seconds more at its measured speed, going on, stopping or
  /// turning back like a patrol (HorizonData::standing_safe_seconds); a
  /// backup must end so too. A team stopped there by failed plans is not
  /// run into by an obstacle that keeps to its line. Default 0 (off): on
  /// random runs it traded reached goals for strikes (docs/algorithms.md
  /// section 13, bench/README.md).
  double standing_safe_seconds = 0.0;
  /// S > 0: every plan ends where the formation, standing, keeps clear of
  /// each moving obstacle's constant-velocity prediction for S seconds after
  /// the horizon (HorizonData::terminal_clear_seconds): a plan that only
  /// keeps clear until T_h may end in a mover's way, and every plan after it
  /// is then infeasible while the mover comes on. Default 0 (off).
  double terminal_clear_seconds = 0.0;
  /// When no program gives a plan that may run, execute the next T_e of the
  /// last plan that ran (its planned steps, not its standing tail) if those
  /// steps keep clear of every place each obstacle can reach at its measured
  /// speed; the next solve starts warm from it. Without it the robots stop
  /// and plan again from rest, whose uncapped-by-T_e solve is what broke the
  /// real-time budget when re-planning every control period. Default true.
  bool backup_from_remainder = true;
  /// A backup runs only if the rest of its planned steps, after the T_e it
  /// executes, also keeps clear of every obstacle's constant-velocity
  /// prediction as measured now (to 1e-5 m). Default true since stop 25
  /// (docs/algorithms.md section 13): paper_sim at T_e = T_c with
  /// --reproducible arrived where without it the team was struck standing.
  bool backup_checks_planned_steps = true;
  /// An escape's backup, which keeps its executed T_e clear of the strikers'
  /// predictions instead of their reach, runs only if that part also keeps
  /// clear of each striker's way to its prediction
  /// (PredictedObstacle::OnItsWay): where it would be had it stopped. Default
  /// true since stop 41: on the depot map (campaign seed 500054) a crossing
  /// mover parked 0.2 s after such a backup began, and the object met it
  /// 1.8 s later where the prediction had it gone.
  bool escape_backup_keeps_clear_of_stops = true;
  /// The same for the escape programs' executed T_e (HorizonData::way_steps).
  /// Default true since stop 43: on the depot map (seed 500054, solves
  /// uncapped) a crossing mover parked at its end 0.2 s into an escape
  /// program's plan, and base 3 met it 1.8 s later (-0.015 m) where the
  /// prediction had it gone.
  bool escape_keeps_clear_of_stops = true;
  /// When no program (nor the backup) gives a plan that may run, and the
  /// formation standing still would meet an obstacle's prediction within the
  /// horizon, try the escapes before stopping: the last plan's next T_e if
  /// it keeps clear of the predictions (no solve needed: what a robot still
  /// holding that plan does when the next is late), else the escape program,
  /// the evasive program with the executed T_e kept clear of the predictions
  /// (the paper's rule) instead of the obstacles' whole reach. Both give up
  /// a guarantee that no motion could keep; standing, the team would be run
  /// into if the obstacle goes on as predicted. Each is tried first giving
  /// it up only against the obstacles that would strike the team standing
  /// (the others' reach still kept), then against all. Off when evasive_slack_weight
  /// is 0 (the paper's policy). Default true since stop 25: on 40 random runs
  /// (seeds 400001..400040, bench/stress campaign) the escape program took
  /// strikes on a standing team from 7 to 3 and reached goals from 30 to 35
  /// (docs/algorithms.md section 13; stop 21 measured no gain on the code of then).
  bool escape_when_standing_is_struck = true;
  /// A warm start that breaks rows (a new prediction crosses the shifted
  /// plan, by more than 1e-3) is solved first as the elastic program: the
  /// evasive program with every step's dynamic rows relaxed by its slack,
  /// none kept hard. Its start meets every row, and where the slack ends at
  /// most feasibility_tolerance its plan keeps every row of the hard
  /// program, so it runs as that program's plan; otherwise the hard program
  /// is solved as before with the time left. The hard program from such a
  /// start takes the violation at once in its Newton steps, which the input
  /// bounds cut to 1e-4..1e-2 for tens of iterations. Measured on the
  /// paper_sim closed loop (bench/README.md "Stop 27"): the five warm starts
  /// that broke rows (by 0.17-0.68) took 255, 300 (limit), 171, 300 (limit)
  /// and 214 iterations as the hard program, 96, 300 (limit), 110, 127 and
  /// 75 as the elastic one, which ended with slack <= 2.4e-9 in four. Off
  /// when evasive_slack_weight is 0. Default true.
  bool elastic_when_start_breaks_rows = true;
  /// The barrier update of the elastic program's solves (every other
  /// program keeps options.solver.barrier). Its start meets every row but is
  /// far from its solution (slack 1 m^2 at a weight of 1e6), and the slack
  /// follows the barrier down. Measured on 206 elastic programs each solved
  /// both ways to convergence (bench/README.md "Stop 34"), median iterations
  /// of those feasible both ways, adaptive against monotone: paper_sim at
  /// T_e = T_c 30 against 51 (12 of 17 against 0 within the ~40 that fit a
  /// 0.225 s cap; 10 of 11 real-time runs reached with it, 8 of 13 without),
  /// uturn_oncoming 36 against 41, but zigzag_crossers 48 against 42 and
  /// hairpin_patrol 101 against 68; 4 of the 161 feasible monotone were not
  /// adaptive, and the 200-seed campaign had 27 runs struck while standing
  /// against 21-22.
  /// Default kMonotone.
  solver::BarrierStrategy elastic_barrier = solver::BarrierStrategy::kMonotone;
  /// Prune the elastic program's rows as the hard program's (face_prune_distance
  /// at the warm start, the slack taken as 0; every row checked after). Its
  /// solves got ~40 % cheaper (compare's four: 52-73 ms -> 27-48 ms; paper_sim
  /// at T_e = 3 s, solve mean 0.381 -> 0.317 s), but paper_sim at T_e = T_c
  /// reached in 11 of 14 real-time runs against 13 of 14, and the 200-seed
  /// campaign came out 167 / 11 / 21 struck against 172 / 9 / 19, both
  /// within their noise (bench/README.md "Stop 35"). Default false.
  bool prune_elastic_program = false;
  /// When standing would be struck and no plan may run, try before the
  /// escapes the retreat program: the evasive program (every guard kept)
  /// started from the team's last executed steps run backwards, in the
  /// regions they were planned in. The way the team came was free of the
  /// static obstacles when it passed, so its start is near-feasible where
  /// a plan from rest is not (seed 200046: twelve plans from rest in a row
  /// hit the iteration limit while a mover came down on the standing team).
  /// Off when evasive_slack_weight is 0. Default true.
  bool retreat_when_standing_is_struck = true;
  bool IsValid(std::string* error) const;
};

/// The route from the offline stage: reference samples every dt and the
/// convex regions, with the region each sample is assigned to.
struct Route {
  std::vector<Vec2> samples;
  std::vector<geometry::HPolygon> regions;  ///< in path order
  std::vector<int> sample_region;           ///< one per sample
  /// Object yaw per sample (FittingYaws), or empty: the controller fills it
  /// at its first plan from the formation it is given then.
  std::vector<double> sample_yaw;

  /// Sample j's region: the deepest containing one among the current region
  /// and the next, never going back. When `ends_in_goal_region`, the last
  /// region is the one centred on the goal and serves only the last sample
  /// (the goal). The steps of a horizon do not take these (RegionsPerStep
  /// follows the plan); the yaw reference and the pull read them.
  static Route Build(std::vector<Vec2> samples, std::vector<geometry::HPolygon> regions,
                     bool ends_in_goal_region = false);
};

struct HorizonPlan {
  solver::SolveResult solve;
  bool executable = false;             ///< feasible to the tolerance: may be executed
  /// Largest violation of the program's starting guess (bounds and rows,
  /// pruned rows left out).
  double start_violation = 0.0;
  /// The hard program was not solved: its start broke inequality rows by
  /// more than the caller allowed (ControllerOptions::elastic_when_start_breaks_rows).
  bool skipped_infeasible_start = false;
  /// This plan is the elastic program's, with its slack at most the
  /// feasibility tolerance: it keeps every row of the hard program.
  bool elastic = false;
  std::vector<FormationState> states;  ///< k = 0..N
  std::vector<std::vector<Eigen::VectorXd>> inputs;  ///< [k][robot], k < N
  int reference_index = 0;             ///< lambda: the horizon's reference is p_r(lambda + k)
  int nearest_index = 0;               ///< the reference sample nearest the object at the horizon's start
  /// Reference samples per step: ControllerOptions::lane_crossing_pace
  /// where a mover's lane lies ahead, else 1.
  int reference_pace = 1;
  /// The sample the reference is held at short of a lane it may not enter
  /// yet (ControllerOptions::lane_gate), or -1.
  int lane_gate = -1;
  int num_variables = 0, num_constraints = 0;
  double setup_seconds = 0.0;          ///< building the NLP and its patterns
  double full_region_violation = 0.0;  ///< of the plan against every row, pruned ones included
  bool resolved_with_all_faces = false;  ///< the pruned NLP's plan broke a pruned row
  /// The hard program's plan could not run; this executable plan is the
  /// evasive program's (ControllerOptions::evasive_slack_weight), with
  /// predicted_intrusion its slack: the worst predicted intrusion after T_e,
  /// m^2 of squared distance (0 when it avoided every obstacle after all).
  bool evasive = false;
  double predicted_intrusion = 0.0;
  /// This executable plan is the escape program's
  /// (ControllerOptions::escape_when_standing_is_struck); evasive too.
  bool escape = false;
  /// This executable plan is the retreat program's
  /// (ControllerOptions::retreat_when_standing_is_struck); evasive too.
  bool retreat = false;
  /// No program's plan could run; this is the last executed plan shifted by
  /// T_e (ControllerOptions::backup_from_remainder). `solve` is the failed
  /// solve's; `backup_violation` the largest violation of the plan that runs.
  bool backup = false;
  double backup_violation = 0.0;
  /// Largest bound or constraint violation of what runs: the solve's, or the
  /// backup's.
  double ExecutedViolation() const { return backup ? backup_violation : solve.max_violation; }
  /// The route region of step 0 (RegionsPerStep).
  int first_region = 0;
  /// The plan's last step was pulled into the region after its own
  /// (ControllerOptions::pull_weight).
  bool pulled = false;
  /// A dynamic obstacle was already nearer than d_safe_dyn at the start: the
  /// plan kept this much instead (m, the smallest over such obstacles;
  /// infinity when none was).
  double kept_dynamic_margin = solver::kInfinity;
  /// Of the NLP solved (HorizonNlp::RowKeys), with warm_start_multipliers
  /// or a solve out of time (resume_unfinished_solves).
  std::vector<std::uint64_t> row_keys;
  /// The hard program went on from NmpcController::Prepare's solution (the
  /// horizon started where, and measured the obstacles as, it predicted).
  bool prepared = false;
};

/// Which program a horizon's solve builds: the paper's hard one by default.
struct ProgramKind {
  /// > 0: the evasive program (HorizonData::dynamic_slack_weight).
  double slack_weight = 0.0;
  /// Steps 1..T_e keep clear of the obstacles' reach (false: of their
  /// predictions, the escape program).
  bool guard_executed_part = true;
  /// With slack_weight > 0: every step's dynamic rows relaxed, none hard (the
  /// elastic program); otherwise those after T_e only.
  bool soft_from_start = false;
  /// Build the program but do not solve it when its start breaks an
  /// inequality row (clearance of faces, wedges, obstacles) by more than this
  /// (HorizonPlan::skipped_infeasible_start); broken dynamics do not count.
  double skip_above_start_violation = solver::kInfinity;
  /// The start is the horizon's guess, so a solve that ran out of time last
  /// period may be resumed (ControllerOptions::resume_unfinished_solves);
  /// false for a start of its own (the retreat's).
  bool resumes_unfinished = true;
};

class NmpcController {
 public:
  /// `model` must outlive the controller.
  /// @throws std::invalid_argument for invalid options or an empty route.
  NmpcController(const FormationModel& model, Route route, ControllerOptions options,
                 std::unique_ptr<solver::NlpSolver> solver);
  /// A temporary model would dangle (the controller keeps a reference).
  NmpcController(FormationModel&& model, Route route, ControllerOptions options, std::unique_ptr<solver::NlpSolver> solver) = delete;

  /// Plans from `x0`, with obstacles as measured at this instant.
  HorizonPlan Plan(const FormationState& x0, const std::vector<PredictedObstacle>& measured);

  /// The preparation of ControllerOptions::prepare_next_plan, called after a
  /// Plan whose plan executes its whole T_e, with the obstacles that Plan
  /// measured: the next horizon's plan, made by a copy of this controller
  /// from where the plan ends against each obstacle moved on by T_e at its
  /// velocity. Its solution is kept for the next Plan only if it is an
  /// executable plan of the hard program. Returns that plan (its solve
  /// timing is the preparation's cost; none when nothing was prepared).
  HorizonPlan Prepare(const std::vector<PredictedObstacle>& measured);

  /// Forget the last plan: the next one starts from rest (Plan does this
  /// itself after a plan that may not be executed).
  void ResetWarmStart() { last_.reset(); }

  const ControllerOptions& options() const { return options_; }
  const Route& route() const { return route_; }
  /// Distance along the reference still to go from index lambda, m.
  double RemainingReference(int lambda) const;
  /// Distance along the reference from its start to index lambda, m.
  double Progress(int lambda) const { return RemainingReference(0) - RemainingReference(lambda); }

 private:
  /// Sets nearest_ and lead_ for a horizon starting with the object at p.
  void UpdateReferenceIndex(const Vec2& p);
  /// lambda: the horizon's first reference sample, the nearest one plus the lead.
  int Lambda() const { return std::min(static_cast<int>(route_.samples.size()) - 1, nearest_ + lead_ + standing_lead_); }
  /// The reference sample of the horizon's step k: lambda + pace k, held at the goal.
  int ReferenceSample(int k) const {
    return std::min({static_cast<int>(route_.samples.size()) - 1, gate_, Lambda() + pace_ * k});
  }
  /// Sets pace_ and gate_ for a horizon starting with the object at p:
  /// ControllerOptions::lane_crossing_pace when the object or the
  /// reference within the horizon is in a lane of `obstacles`, else 1; and
  /// with lane_gate, the last sample before a lane the team may not enter.
  void CrossLanes(const Vec2& p, const std::vector<PredictedObstacle>& obstacles);
  /// The measurement with what PatrolMemory knows of each mover's turns
  /// (ControllerOptions::learn_patrols; first taken in), else as measured.
  std::vector<PredictedObstacle> Foreseen(const std::vector<PredictedObstacle>& measurement);
  /// The sample nearest p among the reference_search_window samples from
  /// `from` on (a forward search keeps indices monotone on routes that pass
  /// near themselves).
  int NearestSampleFrom(int from, const Vec2& p) const;
  HorizonPlan Solve(const FormationState& x0, const std::vector<PredictedObstacle>& obstacles,
                    const std::vector<FormationState>& states, const std::vector<std::vector<Eigen::VectorXd>>& inputs,
                    const std::vector<int>& region_of_step, double prune_distance, double max_cpu_time,
                    const ProgramKind& kind = {});
  /// The hard program; where ControllerOptions::elastic_when_start_breaks_rows
  /// applies and the warm start breaks its rows, the elastic program first.
  HorizonPlan SolveHardOrElastic(const FormationState& x0, const std::vector<PredictedObstacle>& obstacles,
                                 const std::vector<FormationState>& states,
                                 const std::vector<std::vector<Eigen::VectorXd>>& inputs,
                                 const std::vector<int>& region_of_step, double prune_distance, double cap);
  /// The region of each step, from where the guess is (docs/algorithms.md
  /// §11): step 0 takes the region the executed state was planned in (or
  /// the nearest one it fits); every later step keeps its predecessor's
  /// region or moves on to a later one the guess fits there (and at the step
  /// before). A standing guess therefore meets every static row.
  std::vector<int> RegionsPerStep(const std::vector<FormationState>& guess) const;
  /// The rule before issue 12, the second try near dynamic obstacles: step
  /// k takes the region of reference sample lambda + k where the guess fits
  /// it, else a route neighbour the guess fits, else that region anyway.
  std::vector<int> RegionsByReference(const std::vector<FormationState>& guess) const;
  /// Whether the formation in state s keeps to region r (to the tolerance).
  bool Fits(const FormationState& s, int r) const;
  /// After `plan` could not run, `other` (another program's plan) replaces
  /// it if it may run; the solve time counts both either way. True if it did.
  static bool TryInstead(HorizonPlan& plan, HorizonPlan other);
  struct Motion {
    std::vector<FormationState> states;                ///< k = 0..N
    std::vector<std::vector<Eigen::VectorXd>> inputs;  ///< [k][robot], k < N
  };
  std::vector<Eigen::VectorXd> ZeroInputs() const;
  /// `states`/`inputs` from T_e on, step 0 at x0, the end held still.
  Motion ShiftedByExecuted(const std::vector<FormationState>& states, const std::vector<std::vector<Eigen::VectorXd>>& inputs,
                           const FormationState& x0) const;
  /// Whether the shifted last plan `states` (step 0 at x0) may run as the
  /// backup: its next T_e are planned steps, each of their states keeps
  /// clear of every obstacle's reach r + d_safe_dyn + |v| t at its time (of
  /// its prediction where the obstacle is not reach_guarded: an escape; then
  /// also of its way there, StopsClear),
  /// and (with ControllerOptions::backup_checks_planned_steps, unless
  /// `executed_part_only`) its later planned steps keep clear of the
  /// predictions.
  bool BackupMayRun(const std::vector<FormationState>& states, const std::vector<PredictedObstacle>& obstacles,
                    bool executed_part_only = false) const;
  /// What may run if this period's solves fail without needing a solve,
  /// and what the escapes may give up: none of it depends on the solve, so
  /// it is known before the first one (which leaves time for the programs
  /// that would follow it).
  struct Fallbacks {
    bool backup_may_run = false;          ///< BackupMayRun, its planned steps checked
    bool evasive_backup_may_run = false;  ///< refused only after its executed part: the evasive program's start
    std::vector<PredictedObstacle> from_strikers;  ///< the obstacles, reach guard given up against the strikers
    bool escape_allowed = false;          ///< standing would be struck (escape_when_standing_is_struck)
    bool strikers_only_differ = false;    ///< some obstacle would not strike the team standing
    bool strict_escape_backup = false;    ///< the backup keeps every non-striker's reach
    bool escape_backup_may_run = false;   ///< the backup keeps clear of the predictions at least
    /// Programs a first solve out of time would leave to try: none where a
    /// motion runs without a solve, or from rest where standing is not
    /// struck; else the evasive program, and the retreat and escapes where
    /// standing is struck.
    int programs_after_timeout = 0;
  };
  Fallbacks FallbacksAt(const FormationState& x0, const std::vector<PredictedObstacle>& obstacles,
                        const Motion& backup) const;
  /// Whether `s`, standing, keeps clear of every obstacle along its line
  /// until T_e + standing_safe_seconds (the plans' rows at step T_e): where
  /// a backup ends the team stands if the next plan fails too.
  bool StandsClear(const FormationState& s, const std::vector<PredictedObstacle>& obstacles) const;
  /// Whether `s`, t s on, keeps clear of o's way to its prediction
  /// (OnItsWay), to the rows' tolerance; true without
  /// ControllerOptions::escape_backup_keeps_clear_of_stops.
  bool StopsClear(const FormationState& s, const PredictedObstacle& o, double t) const;
  /// Whether obstacle `o`'s constant-velocity prediction (as the NLP's rows
  /// widen it) meets the formation held still at x0 at a step of the horizon.
  bool StrikesStanding(const FormationState& x0, const PredictedObstacle& o) const;
  /// `obstacles` as an escape plans against them: not reach_guarded, those
  /// that strike the team standing at x0 (`only_strikers`) or all of them.
  std::vector<PredictedObstacle> EscapingFrom(const FormationState& x0, std::vector<PredictedObstacle> obstacles,
                                              bool only_strikers) const;
  /// Yaw reference of each step: the route's yaw at the sample nearest to
  /// where the guess's object is (searched forward from lambda, monotone),
  /// moved by whole turns to stay continuous from the guess's first yaw.
  std::vector<double> YawReference(const std::vector<FormationState>& guess) const;
  /// The obstacles as planned against: a parked one (options().parked_speed)
  /// nearer than d_safe_dyn to the formation at x0 gets the radius it leaves.
  std::vector<PredictedObstacle> WithinReach(const FormationState& x0, std::vector<PredictedObstacle> obstacles) const;
  /// The margin WithinReach kept (HorizonPlan::kept_dynamic_margin).
  double KeptDynamicMargin(const std::vector<PredictedObstacle>& measured, const std::vector<PredictedObstacle>& planned) const;
  /// `old` (of a program with rows `old_keys`) moved by `steps` onto `nlp`.
  solver::Multipliers ShiftedMultipliers(const HorizonNlp& nlp, const solver::Multipliers& old,
                                         const std::vector<std::uint64_t>& old_keys, int steps) const;
  /// The cold-start guess: the formation held still at x0 for the whole
  /// horizon. It satisfies every dynamics, grasp, limit and static row, so
  /// the solver starts feasible; measured on compare.yaml it converges in
  /// 3.3 s where the reference translated rigidly (sideways for
  /// differential-drive bases) took 11 s.
  std::vector<FormationState> GuessFromRest(const FormationState& x0) const;

  const FormationModel& model_;
  Route route_;
  ControllerOptions options_;
  /// Shared with the copy Prepare plans with; the two never solve at once.
  std::shared_ptr<solver::NlpSolver> solver_;
  PatrolMemory patrols_;  ///< ControllerOptions::learn_patrols
  int nearest_ = 0;  ///< the sample nearest the object, searched forward (monotone)
  int pace_ = 1;     ///< reference samples per step this horizon (CrossLanes)
  int gate_ = std::numeric_limits<int>::max();  ///< the last reference sample this horizon (CrossLanes)
  double formation_reach_ = -1.0;  ///< the rigid formation's radius about its object, m (< 0: not yet known)
  int lead_ = 0;     ///< ControllerOptions::reference_lead, in samples
  int standing_lead_ = 0;  ///< the lead beyond its cap while plans run and the team stands
  Vec2 planned_from_ = Vec2::Zero();  ///< the object where the last horizon started
  bool planned_ = false;
  bool left_start_ = false;  ///< some plan of this run was executable (the team left its start)
  int region_now_ = 0;  ///< the region the state being planned from was planned in
  /// A solve's last iterate as motion, its multipliers, their rows and its
  /// barrier parameter (ControllerOptions::resume_unfinished_solves).
  struct UnfinishedSolve {
    Motion motion;
    solver::Multipliers multipliers;
    std::vector<std::uint64_t> row_keys;
    double barrier = 0.0;
    /// A prepared solve's: its whole iterate (slacks included) and the
    /// objective scale it solved with; empty and 0 otherwise.
    std::vector<double> point;
    double objective_scale = 0.0;
  };
  struct LastPlan {
    std::vector<FormationState> states;
    std::vector<std::vector<Eigen::VectorXd>> inputs;
    std::vector<int> regions;  ///< per step
    std::vector<std::uint64_t> row_keys;
    solver::Multipliers multipliers;
    int planned_steps = 0;  ///< of `states`, the rest holds the last one (a backup's shifted tail)
    double max_violation = 0.0;  ///< of the plan when it was made
    /// With a backup: the solve that ran out of time, the next warm start
    /// (its motion empty otherwise).
    UnfinishedSolve unfinished;
  };
  std::shared_ptr<const LastPlan> last_;  ///< shared with Prepare's copy, never changed in place
  /// A plan from rest that ran out of time, resumed by the next plan from
  /// rest if the team still stands where it started.
  std::optional<UnfinishedSolve> resting_;
  /// Prepare's plan for the next horizon, and what it assumed.
  struct Prepared {
    FormationState x0;
    std::vector<PredictedObstacle> obstacles;
    UnfinishedSolve solve;
    std::vector<int> regions;  ///< per step
  };
  std::optional<Prepared> prepared_;
  /// While a Plan's hard program is built: the prepared solve it goes on
  /// from (unshifted), or nullptr.
  const UnfinishedSolve* prepared_start_ = nullptr;
  bool prepared_guess_ = false;  ///< while a Plan's hard program is built from the prepared motion
  /// ... and the obstacles are not as prepared (ControllerOptions::prepared_guess_barrier).
  bool prepared_moved_ = false;
  bool preparing_ = false;  ///< a copy Prepare plans with: its programs keep their row keys
  NmpcController(const NmpcController&) = default;  ///< Prepare's copy
  bool PreparedHere(const FormationState& x0) const;
  /// Whether every step of `states` after the first keeps clear of what the
  /// hard program's obstacle rows ask there (the reach over T_e where
  /// guarded, the prediction after).
  bool MeetsObstacleRows(const std::vector<FormationState>& states, const std::vector<PredictedObstacle>& obstacles) const;
  /// What the hard program's rows keep step k clear of for `o`: its reach
  /// over T_e where guarded, its prediction otherwise.
  ObstacleDisc RowDisc(const PredictedObstacle& o, int k) const;
  bool ObstaclesAsPrepared(const std::vector<PredictedObstacle>& measured) const;
  /// The solve the next one goes on from (from a prepared guess only
  /// prepared_start_, else resume_unfinished_solves'), or nullptr.
  const UnfinishedSolve* Resumed() const;
  /// The steps executed so far, the latest last (at most N): where each
  /// started, its inputs and the region it was planned in.
  struct ExecutedStep {
    FormationState from;
    std::vector<Eigen::VectorXd> inputs;
    int region = 0;
  };
  std::deque<ExecutedStep> executed_;
  FormationState executed_end_;  ///< where the last executed step ended
  /// Appends plan's first T_e to executed_.
  void RecordExecuted(const HorizonPlan& plan, const std::vector<int>& region_of_step);
  /// Whether x0 is where the last executed step ended (to 1e-3): the
  /// executed steps lead back from here.
  bool AtExecutedEnd(const FormationState& x0) const;
  /// The retreat program's start from x0: executed_ backwards (inputs
  /// negated), then standing; false when nothing was executed or x0 is not
  /// where the last executed step ended (to 1e-3).
  bool RetreatGuess(const FormationState& x0, Motion& motion, std::vector<int>& regions) const;
};

std::vector<Face> FacesOf(const geometry::HPolygon& p);

}  // namespace coopmmr::nmpc
