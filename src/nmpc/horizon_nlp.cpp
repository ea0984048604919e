#include "coopmmr/nmpc/horizon_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

namespace coopmmr::nmpc {

namespace {

// Discs of radius r + margin at most half that radius apart covering the
// obstacle's line position + velocity s for s = from .. to; none if it stands.
std::vector<ObstacleDisc> DiscsAlong(const PredictedObstacle& o, double from, double to, double margin) {
  const double disc = o.radius + margin, length = o.velocity.norm() * (to - from);
  if (!(length > 0)) return {};
  const int samples = std::min(64, static_cast<int>(std::ceil(length / (0.5 * disc))));
  std::vector<ObstacleDisc> discs;
  for (int j = 0; j <= samples; ++j) discs.push_back({o.position + o.velocity * (from + (to - from) * j / samples), disc});
  return discs;
}

// Where in its current leg's back-and-forth a patrol is t s after its first
// predicted turn: [0, leg) going back, [leg, 2 leg) coming on again.
double PhaseAfterTurn(const PredictedObstacle& o, double t) { return std::fmod(t - o.turn_in, 2 * o.leg); }

}  // namespace

double PredictedObstacle::Along(double t) const {
  if (!(t > turn_in)) return t;
  if (!std::isfinite(leg)) return turn_in - (t - turn_in);
  const double phase = PhaseAfterTurn(*this, t);
  return phase < leg ? turn_in - phase : turn_in - 2 * leg + phase;
}

Vec2 PredictedObstacle::VelocityAt(double t) const {
  const bool back = t >= turn_in && (!std::isfinite(leg) || PhaseAfterTurn(*this, t) < leg);
  return back ? Vec2(-velocity) : velocity;
}

PredictedObstacle PredictedObstacle::After(double t) const {
  PredictedObstacle o = *this;
  o.position = At(t);
  o.velocity = VelocityAt(t);
  o.time = time + t;
  if (t < turn_in) {
    o.turn_in = turn_in - t;
  } else if (!std::isfinite(leg)) {
    o.turn_in = std::numeric_limits<double>::infinity();  // back the way it came, its far end not known
  } else {
    const double phase = PhaseAfterTurn(*this, t);
    o.turn_in = phase < leg ? leg - phase : 2 * leg - phase;
  }
  return o;
}

std::vector<ObstacleDisc> PredictedObstacle::AlongItsLine(double seconds, double margin) const {
  return DiscsAlong(*this, -seconds, seconds, margin);
}

std::vector<ObstacleDisc> PredictedObstacle::OnItsWay(double t, double margin) const {
  // Along over 0..t spans [lowest, highest]: on to its turn, back at most a leg.
  const double highest = std::min(t, turn_in);
  const double lowest = t <= turn_in ? 0.0 : std::min(0.0, turn_in - std::min(t - turn_in, leg));
  return DiscsAlong(*this, lowest, highest, margin);
}

std::vector<ObstacleDisc> AlongTheirLines(const std::vector<PredictedObstacle>& obstacles, double seconds, double margin) {
  std::vector<ObstacleDisc> discs;
  for (const PredictedObstacle& o : obstacles)
    for (const ObstacleDisc& d : o.AlongItsLine(seconds, margin)) discs.push_back(d);
  return discs;
}

namespace {

std::vector<int> Range(int first, int count) {
  std::vector<int> v(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) v[static_cast<std::size_t>(i)] = first + i;
  return v;
}

std::vector<int> Concat(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::size_t At(int i) { return static_cast<std::size_t>(i); }

enum RowKind { kBaseDynamicsRows = 1, kJointDynamicsRows, kGraspRows, kRobotClearanceRows, kObjectClearanceRows, kPullRows, kBaseSeparationRows };

}  // namespace

HorizonLayout::HorizonLayout(const FormationModel& model, int steps) : model_(&model), steps_(steps) {
  int total_inputs = 0;
  for (const RobotModel& r : model.robots) {
    state_offset_.push_back(total_states_);
    input_offset_.push_back(total_inputs);
    total_states_ += r.num_states();
    total_inputs += r.num_inputs();
  }
  int offset = 0;
  for (int k = 0; k <= steps; ++k) {
    stage_offset_.push_back(offset);
    offset += 4 + total_states_ + (k < steps ? total_inputs : 0);
  }
  num_variables_ = offset;
}

HorizonNlp::HorizonNlp(const FormationModel& model, HorizonData data)
    : model_(model), data_(std::move(data)), layout_(model, data_.steps) {
  const int n = static_cast<int>(model_.robots.size());
  const std::size_t points = At(data_.steps + 1);
  if (data_.steps < 1 || data_.reference.size() != points || data_.faces.size() != points)
    throw std::invalid_argument("HorizonNlp: reference and faces need steps + 1 entries");
  if (!data_.reference_yaw.empty() && data_.reference_yaw.size() != points)
    throw std::invalid_argument("HorizonNlp: reference_yaw needs steps + 1 entries or none");
  if (!(data_.yaw_weight >= 0) || !(data_.terminal_yaw_weight >= 0))
    throw std::invalid_argument("HorizonNlp: yaw weights must be >= 0");
  if (static_cast<int>(data_.initial.robots.size()) != n)
    throw std::invalid_argument("HorizonNlp: initial state has the wrong number of robots");
  for (int i = 0; i < n; ++i)
    if (data_.initial.robots[At(i)].size() != model_.robots[At(i)].num_states())
      throw std::invalid_argument("HorizonNlp: initial robot state has the wrong size");
  num_variables_ = layout_.num_variables();
  if (!data_.prune_at.empty() && data_.prune_at.size() != At(num_variables_))
    throw std::invalid_argument("HorizonNlp: prune_at is not a point of the program");
  if (data_.dynamic_slack_weight > 0) {
    slack_index_ = num_variables_++;
  }
  if (data_.pull_weight < 0 || !std::isfinite(data_.pull_weight))
    throw std::invalid_argument("HorizonNlp: pull_weight must be >= 0 and finite");
  if (!(data_.prediction_spread >= 0) || !std::isfinite(data_.prediction_spread))
    throw std::invalid_argument("HorizonNlp: prediction_spread must be >= 0 and finite");
  if (!(data_.standing_safe_seconds >= 0) || !std::isfinite(data_.standing_safe_seconds))
    throw std::invalid_argument("HorizonNlp: standing_safe_seconds must be >= 0 and finite");
  if (!(data_.terminal_clear_seconds >= 0) || !std::isfinite(data_.terminal_clear_seconds))
    throw std::invalid_argument("HorizonNlp: terminal_clear_seconds must be >= 0 and finite");
  if (!(data_.joint_limit_margin >= 0) || !std::isfinite(data_.joint_limit_margin))
    throw std::invalid_argument("HorizonNlp: joint_limit_margin must be >= 0 and finite");
  if (data_.pull_weight > 0 && !data_.pull_faces.empty()) pull_index_ = num_variables_++;
  BuildBlocks();
  BuildPatterns();
  // Halves of about equal work for two threads: a block's jets cost about
  // the square of its width, and more with its rows.
  std::vector<double> work;
  double total = 0.0;
  for (const auto& b : blocks_) {
    work.push_back(static_cast<double>(b->num_vars() * b->num_vars()) * (2.0 + 0.25 * b->num_rows()));
    total += work.back();
  }
  double sum = 0.0;
  split_ = 0;
  while (split_ < blocks_.size() && sum < 0.5 * total) sum += work[split_++];
  if (data_.evaluation_threads > 1 && split_ < blocks_.size()) helper_ = std::make_unique<HelperThread>();
}

// Key layout: kind 4 bits | robot 8 | step 16 | region 16 | row 20.
HorizonNlp::RowKeyParts HorizonNlp::DecodeKey(std::uint64_t key) {
  return {static_cast<int>(key >> 60), static_cast<int>((key >> 52) & 0xFF), static_cast<int>((key >> 36) & 0xFFFF),
          static_cast<int>((key >> 20) & 0xFFFF), static_cast<int>(key & 0xFFFFF)};
}

std::uint64_t HorizonNlp::ShiftKey(std::uint64_t key, int steps) {
  const std::uint64_t step = (key >> 36) & 0xFFFF;
  return (key & ~(std::uint64_t{0xFFFF} << 36)) | (((step + static_cast<std::uint64_t>(steps)) & 0xFFFF) << 36);
}

void HorizonNlp::AddBlock(std::unique_ptr<StageBlock> block, bool equality, RowTag tag, const std::vector<int>* full_rows) {
  row_is_equality_.insert(row_is_equality_.end(), At(block->num_rows()), equality ? 1 : 0);
  const std::uint64_t region =
      data_.region_of_step.size() > At(tag.step) ? static_cast<std::uint64_t>(data_.region_of_step[At(tag.step)] + 1) : 0;
  const std::uint64_t base = (static_cast<std::uint64_t>(tag.kind) << 60) | (static_cast<std::uint64_t>(tag.robot & 0xFF) << 52) |
                             (static_cast<std::uint64_t>(tag.step & 0xFFFF) << 36) | ((region & 0xFFFF) << 20);
  for (int r = 0; r < block->num_rows(); ++r)
    row_keys_.push_back(base | static_cast<std::uint64_t>(full_rows ? (*full_rows)[At(r)] : r));
  num_rows_ += block->num_rows();
  blocks_.push_back(std::move(block));
}

template <class F>
void HorizonNlp::AddInequalities(std::vector<int> vars, F f, RowTag tag) {
  if (f.num_rows() == 0) return;
  if (data_.prune_at.empty()) {
    AddBlock(MakeBlock(std::move(vars), num_rows_, std::move(f)), false, tag);
    return;
  }
  // The evasive program's slack is not part of the guess: its rows are
  // judged as the hard program's, slack 0, which keeps the most.
  std::vector<double> z, g(At(f.num_rows()));
  for (int v : vars) z.push_back(v == slack_index_ ? 0.0 : data_.prune_at[At(v)]);
  f(z.data(), g.data());
  SelectedRows<F> selected{f, {}};
  for (int r = 0; r < f.num_rows(); ++r)
    if (g[At(r)] > -data_.prune_distance) selected.kept.push_back(r);
  pruned_rows_ += f.num_rows() - selected.num_rows();
  all_inequalities_.push_back(MakeBlock(vars, 0, f));
  const std::vector<int> kept = selected.kept;
  if (selected.num_rows() > 0) AddBlock(MakeBlock(std::move(vars), num_rows_, std::move(selected)), false, tag, &kept);
}

double HorizonNlp::FullViolation(const std::vector<double>& x) const {
  std::vector<double> z, g;
  double worst = -solver::kInfinity;
  if (all_inequalities_.empty()) {  // nothing pruned: the program's own rows are all of them
    std::vector<double> all(At(num_rows_));
    Constraints(x.data(), all.data());
    for (int r = 0; r < num_rows_; ++r)
      if (!row_is_equality_[At(r)]) worst = std::max(worst, all[At(r)]);
    return worst;
  }
  // Pruned: the unpruned blocks hold every inequality, kept rows included.
  for (const auto& block : all_inequalities_) {
    z.resize(At(block->num_vars()));
    g.resize(At(block->num_rows()));
    for (std::size_t c = 0; c < z.size(); ++c) z[c] = x[At(block->vars()[c])];
    block->Values(z.data(), g.data());
    for (double v : g) worst = std::max(worst, v);
  }
  return worst;
}

void HorizonNlp::AddTerminalClearance(std::vector<ObstacleDisc>& discs) const {
  const double dt = model_.dt, end = data_.steps * dt;
  for (const PredictedObstacle& o : data_.obstacles) {
    if (o.velocity.squaredNorm() == 0.0) continue;  // the step's own disc holds it
    for (double after = dt; after <= data_.terminal_clear_seconds + 1e-9; after += dt)
      discs.push_back(o.Predicted(end + after, model_.d_safe_dyn, data_.prediction_spread));
  }
}

void HorizonNlp::BuildBlocks() {
  const int n = static_cast<int>(model_.robots.size());
  const double dt = model_.dt;
  for (int k = 0; k < data_.steps; ++k) {
    for (int i = 0; i < n; ++i) {
      const RobotModel& r = model_.robots[At(i)];
      const int nb = r.type.num_base_inputs();
      const int s = StateIndex(i, k), u = InputIndex(i, k), s1 = StateIndex(i, k + 1);
      AddBlock(MakeBlock(Concat(Concat(Range(s, 3), Range(u, nb)), Range(s1, 3)), num_rows_,
                         BaseDynamics{r.type.base_model, nb, dt}),
               true, {kBaseDynamicsRows, k, i});
      for (int j = 0; j < r.num_joints(); ++j) {
        const std::vector<int> joint{j};
        AddBlock(MakeBlock({s + 3 + j, u + nb + j, s1 + 3 + j}, num_rows_, JointDynamics{dt}), true,
                 {kJointDynamicsRows, k, i}, &joint);
      }
    }
  }
  for (int k = 1; k <= data_.steps; ++k) {
    const std::vector<Face>& faces = data_.faces[At(k)];
    std::vector<ObstacleDisc> obstacles;
    for (const PredictedObstacle& o : data_.obstacles)
      obstacles.push_back(o.StepDisc(k, dt, data_.reachable_set_steps, model_.d_safe_dyn, data_.prediction_spread));
    if (k <= data_.way_steps)
      for (const PredictedObstacle& o : data_.obstacles)
        if (!o.ReachGuardsStep(k, data_.reachable_set_steps))
          for (const ObstacleDisc& d : o.OnItsWay(k * dt, model_.d_safe_dyn)) obstacles.push_back(d);
    if (k == data_.standing_safe_step && data_.standing_safe_seconds > 0)
      for (const ObstacleDisc& d : AlongTheirLines(data_.obstacles, k * dt + data_.standing_safe_seconds, model_.d_safe_dyn))
        obstacles.push_back(d);
    if (k == data_.steps) AddTerminalClearance(obstacles);
    const int o = ObjectIndex(k);
    const bool soft = slack_index_ >= 0 && k > data_.hard_dynamic_steps && !obstacles.empty();
    auto add = [&](std::vector<int> vars, auto rows, RowTag tag) {
      if (!soft) return AddInequalities(std::move(vars), std::move(rows), tag);
      const int slack_at = static_cast<int>(vars.size());
      vars.push_back(slack_index_);
      const int first_soft = rows.num_rows() - rows.num_dynamic_rows();
      AddInequalities(std::move(vars), SlackRelaxedRows<decltype(rows)>{std::move(rows), slack_at, first_soft}, tag);
    };
    for (int i = 0; i < n; ++i) {
      const RobotModel& r = model_.robots[At(i)];
      const std::vector<int> state = Range(StateIndex(i, k), r.num_states());
      AddBlock(MakeBlock(Concat(state, Range(o, 4)), num_rows_, GraspRows{&r}), true, {kGraspRows, k, i});
      add(Concat(state, {o, o + 1, o + 3}), RobotClearanceRows{&r, faces, obstacles, model_.d_safe},
          {kRobotClearanceRows, k, i});
    }
    add({o, o + 1, o + 3}, ObjectClearanceRows{&model_, faces, obstacles}, {kObjectClearanceRows, k, 0});
    for (std::size_t p = 0; p < model_.base_pairs.size(); ++p) {
      const BasePair& pair = model_.base_pairs[p];
      const int a = StateIndex(pair.first, k), b = StateIndex(pair.second, k);
      AddInequalities({a, a + 1, b, b + 1}, BaseSeparationRows{pair.separation},
                      {kBaseSeparationRows, k, static_cast<int>(p)});
    }
  }
  if (pull_index_ >= 0) AddPullRows();
}

// The pull's rows: every disc of the team at the last step against the next
// region's faces, all relaxed by one slack (never pruned: they are the
// point of the program).
void HorizonNlp::AddPullRows() {
  const int k = data_.steps, o = ObjectIndex(k);
  const int robots = static_cast<int>(model_.robots.size());
  auto add = [&](std::vector<int> vars, auto rows, RowTag tag) {
    const int slack_at = static_cast<int>(vars.size());
    vars.push_back(pull_index_);
    AddBlock(MakeBlock(std::move(vars), num_rows_, SlackRelaxedRows<decltype(rows)>{std::move(rows), slack_at, 0}), false, tag);
  };
  for (int i = 0; i < robots; ++i) {
    const RobotModel& r = model_.robots[At(i)];
    RobotClearanceRows rows{&r, data_.pull_faces, {}, model_.d_safe};
    rows.with_wedges = false;
    add(Concat(Range(StateIndex(i, k), r.num_states()), {o, o + 1, o + 3}), rows, {kPullRows, k, i});
  }
  add({o, o + 1, o + 3}, ObjectClearanceRows{&model_, data_.pull_faces, {}}, {kPullRows, k, 0});
}

// Structural nonzeros by probing each block at two random points: an entry
// that is not identically zero is nonzero at a random point with
// probability one, and these functions are polynomials in sines, cosines
// and the variables.
void HorizonNlp::BuildPatterns() {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  std::map<std::pair<int, int>, int> hessian_index;
  auto hessian_entry = [&](int r, int c) {
    const auto key = std::make_pair(std::max(r, c), std::min(r, c));
    const auto [it, inserted] = hessian_index.emplace(key, static_cast<int>(hessian_index.size()));
    return it->second;
  };
  scatter_.resize(blocks_.size());
  std::vector<double> z, jac, hess, w, jac_sum, hess_sum;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const StageBlock& block = *blocks_[b];
    const int nv = block.num_vars(), nr = block.num_rows();
    z.resize(At(nv));
    w.resize(At(nr));
    jac.resize(At(nv * nr));
    hess.resize(At(nv * nv));
    jac_sum.assign(At(nv * nr), 0.0);
    hess_sum.assign(At(nv * nv), 0.0);
    for (int probe = 0; probe < 2; ++probe) {
      for (double& v : z) v = uniform(rng);
      for (double& v : w) v = uniform(rng);
      block.Jacobian(z.data(), jac.data());
      block.WeightedHessian(z.data(), w.data(), hess.data());
      for (std::size_t e = 0; e < jac.size(); ++e) jac_sum[e] += std::abs(jac[e]);
      for (std::size_t e = 0; e < hess.size(); ++e) hess_sum[e] += std::abs(hess[e]);
    }
    Scatter& sc = scatter_[b];
    sc.jac_offset = jacobian_.size();
    for (int r = 0; r < nr; ++r)
      for (int c = 0; c < nv; ++c)
        if (jac_sum[At(r * nv + c)] != 0.0) {
          sc.jac_local.push_back(r * nv + c);
          jacobian_.rows.push_back(block.row0() + r);
          jacobian_.cols.push_back(block.vars()[At(c)]);
        }
    for (int c = 0; c < nv; ++c)
      for (int r = 0; r < nv; ++r) {
        const int gr = block.vars()[At(r)], gc = block.vars()[At(c)];
        if (gr < gc || hess_sum[At(c * nv + r)] == 0.0) continue;  // lower triangle only
        sc.hess_local.push_back(c * nv + r);
        sc.hess_global.push_back(hessian_entry(gr, gc));
      }
  }
  // The cost is a sum of squares of single variables: diagonal entries.
  cost_hessian_.assign(At(num_variables_), -1);
  const int n = static_cast<int>(model_.robots.size());
  for (int k = 0; k <= data_.steps; ++k) {
    for (int c = 0; c < 2; ++c) cost_hessian_[At(ObjectIndex(k) + c)] = hessian_entry(ObjectIndex(k) + c, ObjectIndex(k) + c);
    if (YawWeight(k) > 0) cost_hessian_[At(ObjectIndex(k) + 3)] = hessian_entry(ObjectIndex(k) + 3, ObjectIndex(k) + 3);
    if (k == data_.steps) continue;
    for (int i = 0; i < n; ++i)
      for (int u = 0; u < model_.robots[At(i)].num_inputs(); ++u) {
        const int v = InputIndex(i, k) + u;
        cost_hessian_[At(v)] = hessian_entry(v, v);
      }
  }
  hessian_.rows.assign(hessian_index.size(), 0);
  hessian_.cols.assign(hessian_index.size(), 0);
  for (const auto& [key, index] : hessian_index) {
    hessian_.rows[At(index)] = key.first;
    hessian_.cols[At(index)] = key.second;
  }
}

void HorizonNlp::Bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const {
  std::fill(x_lo, x_lo + num_variables_, -solver::kInfinity);
  std::fill(x_hi, x_hi + num_variables_, solver::kInfinity);
  const int n = static_cast<int>(model_.robots.size());
  for (int k = 0; k <= data_.steps; ++k) {
    for (int i = 0; i < n; ++i) {
      const RobotType& t = model_.robots[At(i)].type;
      for (int j = 0; j < t.num_joints(); ++j) {
        const scenario::Interval& lim = t.joint_limits[At(j)];
        const double margin = std::min(data_.joint_limit_margin, 0.25 * (lim.hi - lim.lo));
        x_lo[StateIndex(i, k) + 3 + j] = lim.lo + margin;
        x_hi[StateIndex(i, k) + 3 + j] = lim.hi - margin;
      }
      if (k == data_.steps) continue;
      const int u = InputIndex(i, k), nb = t.num_base_inputs();
      for (int c = 0; c < nb; ++c) {
        const scenario::Interval& lim = c == nb - 1 ? t.omega : t.v;
        x_lo[u + c] = lim.lo;
        x_hi[u + c] = lim.hi;
      }
      for (int j = 0; j < t.num_joints(); ++j) {
        x_lo[u + nb + j] = t.joint_velocity.lo;
        x_hi[u + nb + j] = t.joint_velocity.hi;
      }
    }
  }
  // The measured state at k = 0 is fixed.
  const Pose4& o = data_.initial.object;
  const double object[4] = {o.x, o.y, o.z, o.yaw};
  for (int c = 0; c < 4; ++c) x_lo[ObjectIndex(0) + c] = x_hi[ObjectIndex(0) + c] = object[c];
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < model_.robots[At(i)].num_states(); ++c)
      x_lo[StateIndex(i, 0) + c] = x_hi[StateIndex(i, 0) + c] = data_.initial.robots[At(i)][c];
  if (slack_index_ >= 0) x_lo[slack_index_] = 0.0;
  if (pull_index_ >= 0) x_lo[pull_index_] = 0.0;
  for (int r = 0; r < num_rows_; ++r) {
    g_lo[r] = row_is_equality_[At(r)] ? 0.0 : -solver::kInfinity;
    g_hi[r] = 0.0;
  }
}

void HorizonNlp::InitialPoint(double* x) const {
  if (initial_point_.size() != At(num_variables_)) throw std::logic_error("HorizonNlp: no initial point set");
  std::copy(initial_point_.begin(), initial_point_.end(), x);
}

double HorizonNlp::YawWeight(int k) const {
  if (data_.reference_yaw.empty() || k == 0) return 0.0;  // yaw^0 is the measured one
  return k == data_.steps ? data_.terminal_yaw_weight : data_.yaw_weight;
}

double HorizonNlp::Cost(const double* x) const {
  double f = 0.0;
  const int n = static_cast<int>(model_.robots.size());
  for (int k = 0; k <= data_.steps; ++k) {
    const Vec2 e = Vec2(x[ObjectIndex(k)], x[ObjectIndex(k) + 1]) - data_.reference[At(k)];
    if (const double wy = YawWeight(k); wy > 0) {
      const double ey = x[ObjectIndex(k) + 3] - data_.reference_yaw[At(k)];
      f += wy * ey * ey;
    }
    if (k == data_.steps) {
      f += model_.terminal_weight * e.squaredNorm();
      continue;
    }
    f += model_.tracking_weights.dot(e.cwiseAbs2());
    for (int i = 0; i < n; ++i) {
      const auto& w = model_.robots[At(i)].control_weights;
      for (std::size_t u = 0; u < w.size(); ++u) f += w[u] * x[InputIndex(i, k) + static_cast<int>(u)] * x[InputIndex(i, k) + static_cast<int>(u)];
    }
  }
  if (slack_index_ >= 0) f += data_.dynamic_slack_weight * x[slack_index_];
  if (pull_index_ >= 0) f += data_.pull_weight * x[pull_index_];
  return f;
}

void HorizonNlp::CostGradient(const double* x, double* gradient) const {
  std::fill(gradient, gradient + num_variables_, 0.0);
  const int n = static_cast<int>(model_.robots.size());
  for (int k = 0; k <= data_.steps; ++k) {
    const int o = ObjectIndex(k);
    const Vec2 e = Vec2(x[o], x[o + 1]) - data_.reference[At(k)];
    const Vec2 w = k == data_.steps ? Vec2::Constant(model_.terminal_weight) : model_.tracking_weights;
    gradient[o] = 2.0 * w.x() * e.x();
    gradient[o + 1] = 2.0 * w.y() * e.y();
    if (const double wy = YawWeight(k); wy > 0) gradient[o + 3] = 2.0 * wy * (x[o + 3] - data_.reference_yaw[At(k)]);
    if (k == data_.steps) continue;
    for (int i = 0; i < n; ++i) {
      const auto& wu = model_.robots[At(i)].control_weights;
      for (std::size_t u = 0; u < wu.size(); ++u) {
        const int v = InputIndex(i, k) + static_cast<int>(u);
        gradient[v] = 2.0 * wu[u] * x[v];
      }
    }
  }
  if (slack_index_ >= 0) gradient[slack_index_] = data_.dynamic_slack_weight;
  if (pull_index_ >= 0) gradient[pull_index_] = data_.pull_weight;
}

void HorizonNlp::Constraints(const double* x, double* g) const {
  std::vector<double> z;
  for (const auto& block : blocks_) {
    z.resize(At(block->num_vars()));
    for (std::size_t c = 0; c < z.size(); ++c) z[c] = x[block->vars()[c]];
    block->Values(z.data(), g + block->row0());
  }
}

void HorizonNlp::JacobianOfBlocks(std::size_t first, std::size_t last, const double* x, double* values) const {
  std::vector<double> z, jac;
  for (std::size_t b = first; b < last; ++b) {
    const StageBlock& block = *blocks_[b];
    z.resize(At(block.num_vars()));
    for (std::size_t c = 0; c < z.size(); ++c) z[c] = x[block.vars()[c]];
    jac.resize(At(block.num_vars() * block.num_rows()));
    block.Jacobian(z.data(), jac.data());
    const Scatter& sc = scatter_[b];
    for (std::size_t e = 0; e < sc.jac_local.size(); ++e) values[At(sc.jac_offset) + e] = jac[At(sc.jac_local[e])];
  }
}

void HorizonNlp::JacobianValues(const double* x, double* values) const {
  if (!helper_) return JacobianOfBlocks(0, blocks_.size(), x, values);
  helper_->RunBoth([&] { JacobianOfBlocks(split_, blocks_.size(), x, values); },
                   [&] { JacobianOfBlocks(0, split_, x, values); });
}

void HorizonNlp::HessianOfBlocks(std::size_t first, std::size_t last, const double* x, const double* lambda,
                                 double* values) const {
  std::fill(values, values + hessian_.size(), 0.0);
  std::vector<double> z, hess;
  for (std::size_t b = first; b < last; ++b) {
    const StageBlock& block = *blocks_[b];
    const Scatter& sc = scatter_[b];
    if (sc.hess_local.empty()) continue;
    z.resize(At(block.num_vars()));
    for (std::size_t c = 0; c < z.size(); ++c) z[c] = x[block.vars()[c]];
    hess.resize(At(block.num_vars() * block.num_vars()));
    block.WeightedHessian(z.data(), lambda + block.row0(), hess.data());
    for (std::size_t e = 0; e < sc.hess_local.size(); ++e) values[sc.hess_global[e]] += hess[At(sc.hess_local[e])];
  }
}

void HorizonNlp::HessianValues(const double* x, double sigma, const double* lambda, double* values) const {
  if (helper_) {
    second_half_.resize(At(hessian_.size()));
    helper_->RunBoth([&] { HessianOfBlocks(split_, blocks_.size(), x, lambda, second_half_.data()); },
                     [&] { HessianOfBlocks(0, split_, x, lambda, values); });
    for (int e = 0; e < hessian_.size(); ++e) values[e] += second_half_[At(e)];
  } else {
    HessianOfBlocks(0, blocks_.size(), x, lambda, values);
  }
  const int n = static_cast<int>(model_.robots.size());
  for (int k = 0; k <= data_.steps; ++k) {
    const int o = ObjectIndex(k);
    const Vec2 w = k == data_.steps ? Vec2::Constant(model_.terminal_weight) : model_.tracking_weights;
    values[cost_hessian_[At(o)]] += sigma * 2.0 * w.x();
    values[cost_hessian_[At(o + 1)]] += sigma * 2.0 * w.y();
    if (const double wy = YawWeight(k); wy > 0) values[cost_hessian_[At(o + 3)]] += sigma * 2.0 * wy;
    if (k == data_.steps) continue;
    for (int i = 0; i < n; ++i) {
      const auto& wu = model_.robots[At(i)].control_weights;
      for (std::size_t u = 0; u < wu.size(); ++u)
        values[cost_hessian_[At(InputIndex(i, k) + static_cast<int>(u))]] += sigma * 2.0 * wu[u];
    }
  }
}

FormationState HorizonLayout::StateAt(const std::vector<double>& x, int k) const {
  FormationState s;
  const int o = ObjectIndex(k);
  s.object = {x[At(o)], x[At(o + 1)], x[At(o + 2)], x[At(o + 3)]};
  for (std::size_t i = 0; i < model_->robots.size(); ++i) {
    const int first = StateIndex(static_cast<int>(i), k);
    s.robots.push_back(Eigen::Map<const Eigen::VectorXd>(x.data() + first, model_->robots[i].num_states()));
  }
  return s;
}

Eigen::VectorXd HorizonLayout::InputAt(const std::vector<double>& x, int robot, int k) const {
  return Eigen::Map<const Eigen::VectorXd>(x.data() + InputIndex(robot, k), model_->robots[At(robot)].num_inputs());
}

std::vector<double> HorizonLayout::Pack(const std::vector<FormationState>& states,
                                     const std::vector<std::vector<Eigen::VectorXd>>& inputs) const {
  std::vector<double> x(At(num_variables_), 0.0);
  for (int k = 0; k <= steps_; ++k) {
    const FormationState& s = states[At(k)];
    const int o = ObjectIndex(k);
    x[At(o)] = s.object.x;
    x[At(o + 1)] = s.object.y;
    x[At(o + 2)] = s.object.z;
    x[At(o + 3)] = s.object.yaw;
    for (std::size_t i = 0; i < model_->robots.size(); ++i) {
      const Eigen::VectorXd& r = s.robots[i];
      std::copy(r.data(), r.data() + r.size(), x.begin() + StateIndex(static_cast<int>(i), k));
      if (k == steps_) continue;
      const Eigen::VectorXd& u = inputs[At(k)][i];
      std::copy(u.data(), u.data() + u.size(), x.begin() + InputIndex(static_cast<int>(i), k));
    }
  }
  return x;
}

}  // namespace coopmmr::nmpc
