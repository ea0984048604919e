#pragma once
// The NMPC of one receding horizon (paper Eq. 5a-5j) transcribed by multiple
// shooting over N steps of dt:
//
// variables, stage by stage (k = 0..N; inputs only for k < N):
//   [o^k (x, y, z, yaw) | s_1^k .. s_n^k | u_1^k .. u_n^k]
// constraints:
//   dynamics  s_i^{k+1} - RK4(s_i^k, u_i^k) = 0                 k = 0..N-1
//   grasp     g_i(o^k, s_i^k) = 0 (5 rows)                      k = 1..N
//   clearance static discs in region P_k, wedges, dynamic discs k = 1..N
//             base separation of the model's base pairs          k = 1..N
//   bounds    joint and input limits; o^0, s^0 fixed to the measured state
// cost:
//   sum_{k<N} u^T W_u u + e^T W_e e + W_N |e^N|^2,  e^k = o^k_xy - p_r^k.
//
// The grasp rows at k = 0 are left out: with the state fixed they would be
// constant rows of a rank-deficient Jacobian.

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "coopmmr/nmpc/formation_model.hpp"
#include "coopmmr/nmpc/helper_thread.hpp"
#include "coopmmr/solver/nlp.hpp"
#include "coopmmr/nmpc/stage_block.hpp"
#include "coopmmr/nmpc/stage_functions.hpp"

namespace coopmmr::nmpc {

/// A dynamic obstacle as measured at the horizon's start, predicted at
/// constant velocity: p(t0 + t) = position + velocity t.
struct PredictedObstacle {
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double radius = 0.0;
  /// Whether the steps within HorizonData::reachable_set_steps keep clear of
  /// its Reach (true) or of its prediction only (false: an escape from an
  /// obstacle that would run into the team standing still, which no motion
  /// may keep clear of its whole reach). Default true.
  bool reach_guarded = true;
  /// s, when it was measured (the horizon's start): what PatrolMemory
  /// times its turns by. Default 0.
  double time = 0.0;
  /// s until it turns back: a patrol's next turning point, known from an
  /// earlier turn there (PatrolMemory), or infinity (the paper: on at
  /// constant velocity). Default infinity.
  double turn_in = std::numeric_limits<double>::infinity();
  /// s a leg between its two turning points takes: after turn_in it turns
  /// back again every `leg` s, or never (infinity: the other end is not
  /// known). Default infinity.
  double leg = std::numeric_limits<double>::infinity();
  /// How far along its measured velocity it is predicted t s on, in s of
  /// that velocity: t until turn_in, then back and forth between turn_in and
  /// turn_in - leg (a triangle wave). t < 0 goes back along its line.
  double Along(double t) const;
  /// Where it is predicted t s on: position + velocity Along(t).
  Vec2 At(double t) const { return position + velocity * Along(t); }
  /// Its predicted velocity t >= 0 s on: +-velocity as Along goes.
  Vec2 VelocityAt(double t) const;
  /// The obstacle as predicted t >= 0 s on, measured then: At(t),
  /// VelocityAt(t), time + t, and its turns counted from then.
  PredictedObstacle After(double t) const;
  /// Everywhere it can be t s on at its measured speed, whatever it turns
  /// to or stops, widened by `margin`: radius r + margin + |v| t about position.
  ObstacleDisc Reach(double t, double margin) const { return {position, radius + margin + velocity.norm() * t}; }
  /// Its constant-velocity prediction t s on, widened by margin + spread |v| t.
  ObstacleDisc Predicted(double t, double margin, double spread = 0.0) const {
    return {At(t), radius + margin + spread * velocity.norm() * t};
  }
  /// Whether step k's rows keep clear of its Reach: k within the first
  /// `reach_steps` (HorizonData::reachable_set_steps) and reach_guarded.
  bool ReachGuardsStep(int k, int reach_steps) const { return k <= reach_steps && reach_guarded; }
  /// What step k (at t = k dt) keeps clear of: its Reach where
  /// ReachGuardsStep, its widened prediction otherwise.
  ObstacleDisc StepDisc(int k, double dt, int reach_steps, double margin, double spread) const {
    return ReachGuardsStep(k, reach_steps) ? Reach(k * dt, margin) : Predicted(k * dt, margin, spread);
  }
  /// Everywhere along its line of motion it can be within `seconds` at its
  /// measured speed, going on, stopping or turning back (a patrol's
  /// reversal): the segment position +- v seconds covered by discs of
  /// radius r + margin at most half that radius apart (at most 64; none for
  /// a standing obstacle, whose disc the step's own rows hold). What a
  /// formation standing still must keep clear of for that long.
  std::vector<ObstacleDisc> AlongItsLine(double seconds, double margin) const;
  /// Everywhere it can be t s on if it goes on as predicted (At) or
  /// stops on the way: the part of its line At covers over 0..t, covered as AlongItsLine
  /// covers its line (none for a standing obstacle). Where an escape gives
  /// up an obstacle's reach, what its executed part still keeps clear of: a
  /// mover that parks is where the prediction had it leave (campaign seed
  /// 500054, struck by the object at the end of an escape's backup).
  std::vector<ObstacleDisc> OnItsWay(double t, double margin) const;
};

/// Every obstacle's AlongItsLine(seconds, margin), one list: what standing
/// safety keeps the formation clear of (the NLP's rows at its step, the
/// controller's check of a backup's end).
std::vector<ObstacleDisc> AlongTheirLines(const std::vector<PredictedObstacle>& obstacles, double seconds, double margin);

/// Everything one horizon needs beyond the model.
struct HorizonData {
  int steps = 0;                                 ///< N >= 1
  FormationState initial;                        ///< the state at k = 0
  /// rad, >= 0: the joint positions of steps 1..N are bounded this far
  /// inside their limits. The robots execute the inputs integrated by RK4,
  /// which differ from the program's states by the dynamics rows' residuals;
  /// a margin of N times the largest residual a plan may run with keeps the
  /// executed joints within their limits. Default 0.
  double joint_limit_margin = 0.0;
  std::vector<Vec2> reference;                   ///< p_r for k = 0..N
  /// Object yaw reference for k = 0..N, or empty (the paper: position only).
  /// With it the cost gains yaw_weight (yaw^k - reference_yaw^k)^2 for
  /// 0 < k < N and terminal_yaw_weight times that at k = N.
  std::vector<double> reference_yaw;
  double yaw_weight = 0.0;           ///< per rad^2 and step, >= 0
  double terminal_yaw_weight = 0.0;  ///< per rad^2, >= 0
  /// Faces a . p <= b of the convex region each step must keep to, k = 0..N
  /// ([0] unused); a subset of the region's faces when the controller has
  /// pruned ones far from the formation (it checks the full region after).
  std::vector<std::vector<Face>> faces;
  std::vector<PredictedObstacle> obstacles;
  /// Steps 1..reachable_set_steps keep clear of everywhere each obstacle can
  /// be at its measured speed, whatever it turns to or stops: a disc about
  /// its position at the start of radius r + |v| t (obstacles with
  /// reach_guarded false: their prediction). Later steps take the paper's
  /// constant-velocity prediction. Default 0 (the paper throughout).
  int reachable_set_steps = 0;
  /// Steps 1..way_steps also keep clear, for each obstacle planned against
  /// at its prediction there rather than its reach (an escape's), of its way
  /// to that prediction (OnItsWay): where it would be had it stopped since.
  /// Default 0.
  int way_steps = 0;
  /// The constant-velocity prediction's margin grows along the horizon:
  /// at step k its disc has radius r + d_safe_dyn + prediction_spread |v| k dt.
  /// The true obstacle stays inside that disc if it turns by at most
  /// 2 asin(spread / 2) or slows to no less than (1 - spread) |v| (it is
  /// then off the prediction by at most spread |v| t). >= 0; default 0 (the
  /// paper's prediction).
  double prediction_spread = 0.0;
  /// > 0: at step standing_safe_step the formation also keeps clear of
  /// everywhere along each obstacle's line of motion it can be until
  /// standing_safe_seconds after that step, going on, stopping or turning
  /// back (PredictedObstacle::AlongItsLine over k dt + standing_safe_seconds),
  /// so that a team stopped there by failed plans is not run into by an
  /// obstacle that keeps to its line. Default 0 (off).
  double standing_safe_seconds = 0.0;
  int standing_safe_step = 0;
  /// > 0: the last step N also keeps clear of each moving obstacle's
  /// constant-velocity prediction at N dt + j dt for every j dt <=
  /// terminal_clear_seconds: the plan does not end where the team, standing
  /// there, would be run into by an obstacle going on as predicted just
  /// after the horizon (its next plan could only watch it come). Default 0.
  double terminal_clear_seconds = 0.0;
  /// When not empty (a point of the program without the evasive slack,
  /// e.g. the warm start): inequality rows with g <= -prune_distance there,
  /// the slack taken as 0, are left out of the program; FullViolation still
  /// checks them.
  std::vector<double> prune_at;
  double prune_distance = 0.5;
  /// The route region of each step (k = 0..N), when known: it tells rows
  /// of different regions apart in RowKeys (for warm-starting multipliers).
  std::vector<int> region_of_step;
  /// > 0 makes this the evasive program: the dynamic-obstacle rows of steps
  /// k > hard_dynamic_steps become g - s <= 0 with one slack s >= 0 shared
  /// by all of them (the program's last variable), and weight * s joins the
  /// cost. Its solution keeps the worst predicted intrusion after step
  /// hard_dynamic_steps smallest while every other row stays hard. 0
  /// (default): every row hard, the paper's program.
  double dynamic_slack_weight = 0.0;
  int hard_dynamic_steps = 0;
  /// The pull into the next region: when pull_weight > 0 and pull_faces is
  /// not empty, every disc of the team at the last step N is asked to keep
  /// to these faces too, softly: a . c + r + d_safe - b <= p for one slack
  /// p >= 0 (a variable after the evasive slack), and pull_weight * p joins
  /// the cost. The hard rows of step N keep it in its own region, so the
  /// plan ends where both regions hold the formation if it can get there:
  /// the next horizon may then assign the next region (controller).
  std::vector<Face> pull_faces;
  double pull_weight = 0.0;  ///< per m of violation, >= 0
  /// Threads sharing the Jacobian and Hessian evaluations (blocks split in
  /// fixed halves, so results do not depend on timing). Default 1.
  int evaluation_threads = 1;
};

/// Where each stage's variables sit in x (depends only on the team and N).
class HorizonLayout {
 public:
  HorizonLayout(const FormationModel& model, int steps);
  int steps() const { return steps_; }
  int num_variables() const { return num_variables_; }
  int ObjectIndex(int k) const { return stage_offset_[static_cast<std::size_t>(k)]; }
  int StateIndex(int robot, int k) const { return ObjectIndex(k) + 4 + state_offset_[static_cast<std::size_t>(robot)]; }
  /// @pre k < steps()
  int InputIndex(int robot, int k) const {
    return ObjectIndex(k) + 4 + total_states_ + input_offset_[static_cast<std::size_t>(robot)];
  }
  /// A point of the program from states (k = 0..N) and inputs (k < N).
  std::vector<double> Pack(const std::vector<FormationState>& states,
                           const std::vector<std::vector<Eigen::VectorXd>>& inputs) const;
  FormationState StateAt(const std::vector<double>& x, int k) const;
  Eigen::VectorXd InputAt(const std::vector<double>& x, int robot, int k) const;

 private:
  const FormationModel* model_;
  int steps_ = 0;
  std::vector<int> stage_offset_, state_offset_, input_offset_;
  int total_states_ = 0, num_variables_ = 0;
};

class HorizonNlp final : public solver::Nlp {
 public:
  /// @pre data.reference.size() == data.faces.size() == data.steps + 1;
  ///      initial matches the model's robots. `model` must outlive this.
  /// @throws std::invalid_argument otherwise.
  HorizonNlp(const FormationModel& model, HorizonData data);

  // Layout.
  const HorizonLayout& layout() const { return layout_; }
  int steps() const { return data_.steps; }
  int ObjectIndex(int k) const { return layout_.ObjectIndex(k); }
  int StateIndex(int robot, int k) const { return layout_.StateIndex(robot, k); }
  int InputIndex(int robot, int k) const { return layout_.InputIndex(robot, k); }
  FormationState StateAt(const std::vector<double>& x, int k) const { return layout_.StateAt(x, k); }
  Eigen::VectorXd InputAt(const std::vector<double>& x, int robot, int k) const { return layout_.InputAt(x, robot, k); }
  std::vector<double> Pack(const std::vector<FormationState>& states,
                           const std::vector<std::vector<Eigen::VectorXd>>& inputs) const {
    return layout_.Pack(states, inputs);
  }
  void SetInitialPoint(std::vector<double> x) { initial_point_ = std::move(x); }
  const HorizonData& data() const { return data_; }
  const std::vector<std::unique_ptr<StageBlock>>& blocks() const { return blocks_; }
  /// Largest violation at x of every inequality row, those pruned included
  /// (<= 0 when all hold).
  double FullViolation(const std::vector<double>& x) const;
  /// What each row means, independent of the horizon it is in: kind, step,
  /// robot, region and the row's index among its block's unpruned rows
  /// (ShiftKey moves a key by steps). Rows of two horizons with equal keys
  /// (after the shift) are the same constraint.
  const std::vector<std::uint64_t>& RowKeys() const { return row_keys_; }
  static std::uint64_t ShiftKey(std::uint64_t key, int steps);
  /// A row key's parts (kind: 1 base dynamics, 2 joint dynamics, 3 grasp,
  /// 4 robot clearance, 5 object clearance, 6 pull, 7 base separation,
  /// whose "robot" is the index of the FormationModel::BasePair), for traces.
  struct RowKeyParts {
    int kind = 0, robot = 0, step = 0, region = 0, row = 0;
  };
  static RowKeyParts DecodeKey(std::uint64_t key);
  int num_pruned_rows() const { return pruned_rows_; }
  /// Index of the evasive program's slack s, or -1 in the hard program.
  int slack_index() const { return slack_index_; }
  /// Index of the pull's slack p, or -1 without a pull.
  int pull_index() const { return pull_index_; }

  // Nlp.
  int num_variables() const override { return num_variables_; }
  int num_constraints() const override { return num_rows_; }
  void Bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const override;
  void InitialPoint(double* x) const override;
  double Cost(const double* x) const override;
  void CostGradient(const double* x, double* gradient) const override;
  void Constraints(const double* x, double* g) const override;
  const solver::SparsityPattern& JacobianPattern() const override { return jacobian_; }
  void JacobianValues(const double* x, double* values) const override;
  const solver::SparsityPattern& HessianPattern() const override { return hessian_; }
  void HessianValues(const double* x, double sigma, const double* lambda, double* values) const override;

 private:
  struct RowTag {
    int kind = 0, step = 0, robot = 0;
  };
  /// `full_rows`: the block's rows among its unpruned ones (nullptr: all).
  void AddBlock(std::unique_ptr<StageBlock> block, bool equality, RowTag tag, const std::vector<int>* full_rows = nullptr);
  template <class F>
  void AddInequalities(std::vector<int> vars, F f, RowTag tag);
  void BuildBlocks();
  // HorizonData::terminal_clear_seconds's discs, added to the last step's.
  void AddTerminalClearance(std::vector<ObstacleDisc>& discs) const;
  void AddPullRows();
  void BuildPatterns();
  /// The yaw tracking weight of step k (0 without a yaw reference).
  double YawWeight(int k) const;

  const FormationModel& model_;
  HorizonData data_;
  HorizonLayout layout_;
  int num_variables_ = 0, num_rows_ = 0;
  std::vector<std::unique_ptr<StageBlock>> blocks_;
  std::vector<char> row_is_equality_;
  std::vector<std::uint64_t> row_keys_;
  std::vector<std::unique_ptr<StageBlock>> all_inequalities_;  ///< unpruned, for FullViolation
  int pruned_rows_ = 0;
  int slack_index_ = -1;
  int pull_index_ = -1;
  std::vector<double> initial_point_;
  // Per block: which local entries are structurally nonzero and where they go.
  struct Scatter {
    std::vector<int> jac_local;  ///< r * n + c
    int jac_offset = 0;          ///< first index in the Jacobian values
    std::vector<int> hess_local; ///< c * n + r (column-major), r,c local
    std::vector<int> hess_global;///< index into the Hessian values
  };
  std::vector<Scatter> scatter_;
  std::vector<int> cost_hessian_;  ///< value index of each variable's diagonal, or -1
  void JacobianOfBlocks(std::size_t first, std::size_t last, const double* x, double* values) const;
  void HessianOfBlocks(std::size_t first, std::size_t last, const double* x, const double* lambda, double* values) const;
  mutable std::vector<double> second_half_;  ///< the other thread's Hessian sum
  std::size_t split_ = 0;                    ///< first block of the second thread
  std::unique_ptr<HelperThread> helper_;     ///< runs the second half (evaluation_threads > 1)
  solver::SparsityPattern jacobian_, hessian_;
};

}  // namespace coopmmr::nmpc
