// Our interior-point solver: the quasi-definite LDL^T and its inertia, and
// agreement with Ipopt on a classic test problem and on random convex
// programs (tests/nmpc/test_horizon_solvers.cpp: on NMPC horizons).

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <chrono>
#include <random>
#include <thread>

#include "coopmmr/solver/kkt_system.hpp"
#include "coopmmr/solver/nlp_solver.hpp"

namespace coopmmr::solver {
namespace {

std::size_t At(int i) { return static_cast<std::size_t>(i); }

// ---- KKT system -------------------------------------------------------------

struct RandomKkt {
  int n = 12, m = 5;
  SparsityPattern hessian, jacobian;
  std::vector<double> h, j;
  Eigen::MatrixXd dense;  // full K for reference
};

RandomKkt MakeKkt(unsigned seed, double hessian_shift, const Eigen::VectorXd& p, const Eigen::VectorXd& d) {
  RandomKkt k;
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(k.n, k.n);
  for (int r = 0; r < k.n; ++r)
    for (int c = 0; c < k.n; ++c) a(r, c) = normal(rng);
  const Eigen::MatrixXd h = a * a.transpose() / k.n + hessian_shift * Eigen::MatrixXd::Identity(k.n, k.n);
  k.dense = Eigen::MatrixXd::Zero(k.n + k.m, k.n + k.m);
  for (int r = 0; r < k.n; ++r)
    for (int c = 0; c <= r; ++c) {
      k.hessian.rows.push_back(r);
      k.hessian.cols.push_back(c);
      k.h.push_back(h(r, c));
    }
  for (int r = 0; r < k.m; ++r)
    for (int c = 0; c < k.n; ++c)
      if ((r + c) % 3 == 0) {
        k.jacobian.rows.push_back(r);
        k.jacobian.cols.push_back(c);
        k.j.push_back(normal(rng));
        k.dense(k.n + r, c) = k.dense(c, k.n + r) = k.j.back();
      }
  k.dense.topLeftCorner(k.n, k.n) = h + Eigen::MatrixXd(p.asDiagonal());
  k.dense.bottomRightCorner(k.m, k.m) = -Eigen::MatrixXd(d.asDiagonal());
  return k;
}

TEST(KktSystem, SolvesAndCountsTheInertiaOfAQuasiDefiniteSystem) {
  const Eigen::VectorXd p = Eigen::VectorXd::Constant(12, 0.1), d = Eigen::VectorXd::Constant(5, 1e-3);
  RandomKkt k = MakeKkt(1, 0.5, p, d);
  KktSystem system(k.n, k.m, k.hessian, k.jacobian);
  Inertia inertia;
  ASSERT_TRUE(system.Factorize(k.h.data(), 1.0, k.j.data(), p, d, &inertia));
  EXPECT_EQ(inertia.positive, k.n);
  EXPECT_EQ(inertia.negative, k.m);
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(k.n + k.m, -1.0, 2.0);
  const Eigen::VectorXd v = system.Solve(rhs, d, 0.0, 2);
  EXPECT_LT((k.dense * v - rhs).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LT((k.dense * rhs - system.Multiply(rhs, d, 0.0)).lpNorm<Eigen::Infinity>(), 1e-10) << "multiply";
  EXPECT_LT((k.dense * system.Solve(rhs, d, 0.0, 0) - rhs).lpNorm<Eigen::Infinity>(), 1e-10) << "solve0";
}

// Rows 1 and 3 condensed (as the solver does with inequalities): the same
// solves, products and inertia as the whole system, with refinement against
// another row diagonal than the factorised one, and a smaller factor.
TEST(KktSystem, CondensedRowsGiveTheWholeSystemsSolveAndInertia) {
  const Eigen::VectorXd p = Eigen::VectorXd::Constant(12, 0.1);
  Eigen::VectorXd d(5);
  d << 1e-8, 2e-2, 1e-8, 5e-4, 1e-8;
  Eigen::VectorXd exact = d;
  exact[0] = exact[2] = exact[4] = 0.0;
  RandomKkt k = MakeKkt(4, 0.5, p, exact);
  const std::vector<char> condensed{0, 1, 0, 1, 0};
  KktSystem whole(k.n, k.m, k.hessian, k.jacobian), reduced(k.n, k.m, k.hessian, k.jacobian, condensed);
  EXPECT_EQ(reduced.factored_size(), k.n + 3);
  Inertia a, b;
  ASSERT_TRUE(whole.Factorize(k.h.data(), 1.0, k.j.data(), p, d, &a));
  ASSERT_TRUE(reduced.Factorize(k.h.data(), 1.0, k.j.data(), p, d, &b));
  EXPECT_EQ(b.positive, a.positive);
  EXPECT_EQ(b.negative, a.negative);
  EXPECT_EQ(b.negative, k.m);
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(k.n + k.m, -1.0, 2.0);
  const Eigen::VectorXd v = reduced.Solve(rhs, exact, 0.0, 3);
  EXPECT_LT((k.dense * v - rhs).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LT((v - whole.Solve(rhs, exact, 0.0, 3)).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LT((k.dense * rhs - reduced.Multiply(rhs, exact, 0.0)).lpNorm<Eigen::Infinity>(), 1e-10) << "multiply";
  EXPECT_LT(reduced.FactorNonZeros(), whole.FactorNonZeros());
  // A condensed row needs d > 0.
  Eigen::VectorXd broken = d;
  broken[3] = 0.0;
  EXPECT_FALSE(reduced.Factorize(k.h.data(), 1.0, k.j.data(), p, broken, &b));
  EXPECT_THROW(KktSystem(k.n, k.m, k.hessian, k.jacobian, std::vector<char>(2, 1)), std::invalid_argument);
}

TEST(KktSystem, SeesANegativeCurvatureInTheInertia) {
  const Eigen::VectorXd p = Eigen::VectorXd::Zero(12), d = Eigen::VectorXd::Constant(5, 1e-3);
  RandomKkt k = MakeKkt(2, -3.0, p, d);  // H has eigenvalues below zero
  KktSystem system(k.n, k.m, k.hessian, k.jacobian);
  Inertia inertia;
  system.Factorize(k.h.data(), 1.0, k.j.data(), p, d, &inertia);
  EXPECT_NE(inertia.positive, k.n);
}

TEST(KktSystem, RefinementRemovesTheStaticRegularisation) {
  const Eigen::VectorXd p = Eigen::VectorXd::Constant(12, 0.1), exact = Eigen::VectorXd::Zero(5);
  const Eigen::VectorXd regularised = Eigen::VectorXd::Constant(5, 1e-6);
  RandomKkt k = MakeKkt(3, 0.5, p, exact);  // dense K has a zero row block
  KktSystem system(k.n, k.m, k.hessian, k.jacobian);
  ASSERT_TRUE(system.Factorize(k.h.data(), 1.0, k.j.data(), p, regularised, nullptr));
  const Eigen::VectorXd rhs = Eigen::VectorXd::Ones(k.n + k.m);
  const Eigen::VectorXd once = system.Solve(rhs, exact, 0.0, 0), refined = system.Solve(rhs, exact, 0.0, 3);
  EXPECT_LT((k.dense * refined - rhs).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_GT((k.dense * once - rhs).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(KktSystem, CountsTheFactorsEntriesAndMultiplyAdds) {
  // Two variables and one row on both: a minimum-degree order eliminates a
  // variable first, so L holds one entry in each variable's column and no
  // fill, and a factorisation takes 1^2 + 1^2 multiply-adds.
  SparsityPattern hessian, jacobian;
  hessian.rows = {0, 1};
  hessian.cols = {0, 1};
  jacobian.rows = {0, 0};
  jacobian.cols = {0, 1};
  KktSystem system(2, 1, hessian, jacobian);
  const double h[] = {2.0, 3.0}, j[] = {1.0, -1.0};
  ASSERT_TRUE(system.Factorize(h, 1.0, j, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Constant(1, 1e-8), nullptr));
  EXPECT_EQ(system.FactorNonZeros(), 2);
  EXPECT_DOUBLE_EQ(system.FactorMultiplyAdds(), 2.0);
  // Without the row, K is diagonal: nothing below L's diagonal.
  KktSystem diagonal(2, 0, hessian, SparsityPattern{});
  ASSERT_TRUE(diagonal.Factorize(h, 1.0, nullptr, Eigen::VectorXd::Zero(2), Eigen::VectorXd(), nullptr));
  EXPECT_EQ(diagonal.FactorNonZeros(), 0);
  EXPECT_DOUBLE_EQ(diagonal.FactorMultiplyAdds(), 0.0);
}

// ---- Small programs ---------------------------------------------------------

// A dense NLP from callbacks, enough for tests.
class DenseNlp final : public Nlp {
 public:
  int n = 0, m = 0;
  std::vector<double> x_lo, x_hi, g_lo, g_hi, x0;
  std::function<double(const double*)> f;
  std::function<void(const double*, double*)> grad, g;
  std::function<void(const double*, double*)> jac;                    // dense row-major m x n
  std::function<void(const double*, double, const double*, double*)> hess;  // dense n x n
  void Finish() {
    jp_ = {};
    hp_ = {};
    for (int r = 0; r < m; ++r)
      for (int c = 0; c < n; ++c) {
        jp_.rows.push_back(r);
        jp_.cols.push_back(c);
      }
    for (int r = 0; r < n; ++r)
      for (int c = 0; c <= r; ++c) {
        hp_.rows.push_back(r);
        hp_.cols.push_back(c);
      }
  }
  int num_variables() const override { return n; }
  int num_constraints() const override { return m; }
  void Bounds(double* xl, double* xu, double* gl, double* gu) const override {
    std::copy(x_lo.begin(), x_lo.end(), xl);
    std::copy(x_hi.begin(), x_hi.end(), xu);
    std::copy(g_lo.begin(), g_lo.end(), gl);
    std::copy(g_hi.begin(), g_hi.end(), gu);
  }
  void InitialPoint(double* x) const override { std::copy(x0.begin(), x0.end(), x); }
  double Cost(const double* x) const override { return f(x); }
  void CostGradient(const double* x, double* out) const override { grad(x, out); }
  void Constraints(const double* x, double* out) const override { g(x, out); }
  const SparsityPattern& JacobianPattern() const override { return jp_; }
  void JacobianValues(const double* x, double* v) const override { jac(x, v); }
  const SparsityPattern& HessianPattern() const override { return hp_; }
  void HessianValues(const double* x, double sigma, const double* lambda, double* v) const override {
    std::vector<double> full(At(n * n));
    hess(x, sigma, lambda, full.data());
    int e = 0;
    for (int r = 0; r < n; ++r)
      for (int c = 0; c <= r; ++c) v[e++] = full[At(r * n + c)];
  }

 private:
  SparsityPattern jp_, hp_;
};

// Hock & Schittkowski problem 71 (Ipopt's tutorial problem), f* = 17.0140173.
DenseNlp Hs071() {
  DenseNlp p;
  p.n = 4;
  p.m = 2;
  p.x_lo.assign(4, 1.0);
  p.x_hi.assign(4, 5.0);
  p.g_lo = {25.0, 40.0};
  p.g_hi = {kInfinity, 40.0};
  p.x0 = {1.0, 5.0, 5.0, 1.0};
  p.f = [](const double* x) { return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]; };
  p.grad = [](const double* x, double* o) {
    o[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    o[1] = x[0] * x[3];
    o[2] = x[0] * x[3] + 1;
    o[3] = x[0] * (x[0] + x[1] + x[2]);
  };
  p.g = [](const double* x, double* o) {
    o[0] = x[0] * x[1] * x[2] * x[3];
    o[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  };
  p.jac = [](const double* x, double* o) {
    o[0] = x[1] * x[2] * x[3];
    o[1] = x[0] * x[2] * x[3];
    o[2] = x[0] * x[1] * x[3];
    o[3] = x[0] * x[1] * x[2];
    for (int i = 0; i < 4; ++i) o[4 + i] = 2 * x[i];
  };
  p.hess = [](const double* x, double s, const double* l, double* h) {
    Eigen::Map<Eigen::Matrix4d> H(h);
    H.setZero();
    H(0, 0) = s * 2 * x[3];
    H(1, 0) = H(0, 1) = s * x[3];
    H(2, 0) = H(0, 2) = s * x[3];
    H(3, 0) = H(0, 3) = s * (2 * x[0] + x[1] + x[2]);
    H(3, 1) = H(1, 3) = s * x[0];
    H(3, 2) = H(2, 3) = s * x[0];
    H(1, 0) += l[0] * x[2] * x[3];
    H(2, 0) += l[0] * x[1] * x[3];
    H(3, 0) += l[0] * x[1] * x[2];
    H(2, 1) += l[0] * x[0] * x[3];
    H(3, 1) += l[0] * x[0] * x[2];
    H(3, 2) += l[0] * x[0] * x[1];
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < r; ++c) H(c, r) = H(r, c);
    for (int i = 0; i < 4; ++i) H(i, i) += l[1] * 2;
  };
  p.Finish();
  return p;
}

TEST(InteriorPoint, SolvesHs071LikeIpopt) {
  const DenseNlp p = Hs071();
  SolverOptions options;
  options.bound_push = 1e-2;
  const SolveResult ours = MakeInteriorPointSolver()->Solve(p, options);
  const SolveResult ipopt = MakeIpoptSolver()->Solve(p, options);
  ASSERT_TRUE(ours.converged()) << ToString(ours.status);
  ASSERT_TRUE(ipopt.converged());
  EXPECT_NEAR(ours.cost, 17.0140173, 1e-6);
  EXPECT_NEAR(ours.cost, ipopt.cost, 1e-6 * std::abs(ipopt.cost));
  EXPECT_LT(ours.max_violation, 1e-8);
}

// The settings bench/solver_ab compares must all still solve a nonconvex
// program (HS071's Hessian is indefinite at its start) to its optimum.
TEST(InteriorPoint, SolvesHs071WithEveryBarrierUpdateAndPerturbationOrder) {
  const DenseNlp p = Hs071();
  struct Setting {
    double factor, power;
    bool perturb_after_perturbed;
  };
  for (const Setting& setting : {Setting{0.2, 1.5, true}, Setting{0.5, 1.5, false}, Setting{0.2, 2.0, false}, Setting{0.1, 10.0, true}}) {
    SolverOptions options;
    options.bound_push = 1e-2;
    options.barrier_decrease_factor = setting.factor;
    options.barrier_decrease_power = setting.power;
    options.perturb_after_perturbed = setting.perturb_after_perturbed;
    ASSERT_TRUE(options.IsValid(nullptr));
    const SolveResult r = MakeInteriorPointSolver()->Solve(p, options);
    ASSERT_TRUE(r.converged()) << setting.factor << " " << setting.power << ": " << ToString(r.status);
    EXPECT_NEAR(r.cost, 17.0140173, 1e-6) << setting.factor << " " << setting.power;
    EXPECT_LT(r.max_violation, 1e-8);
  }
}

// The first gauss_newton_iterations Hessians are the objective's alone:
// the solver passes no constraint multipliers for them, and passes them
// again after; HS071 still ends at its optimum.
TEST(InteriorPoint, TheFirstGaussNewtonIterationsLeaveOutTheConstraintsCurvature) {
  DenseNlp p = Hs071();
  std::vector<bool> with_multipliers;
  const auto exact = p.hess;
  p.hess = [&](const double* x, double s, const double* l, double* h) {
    with_multipliers.push_back(l[0] != 0.0 || l[1] != 0.0);
    exact(x, s, l, h);
  };
  SolverOptions options;
  options.bound_push = 1e-2;
  options.gauss_newton_iterations = 3;
  ASSERT_TRUE(options.IsValid(nullptr));
  const SolveResult r = MakeInteriorPointSolver()->Solve(p, options);
  ASSERT_TRUE(r.converged()) << ToString(r.status);
  EXPECT_NEAR(r.cost, 17.0140173, 1e-6);
  ASSERT_GT(with_multipliers.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_FALSE(with_multipliers[i]) << "Hessian " << i;
  EXPECT_TRUE(std::all_of(with_multipliers.begin() + 3, with_multipliers.end(), [](bool b) { return b; }));
  std::string error;
  options.gauss_newton_iterations = -1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("gauss_newton_iterations"), std::string::npos);
}

// min -|x - c|^2 on the box [-1, 1]^3 with sum x <= 2: the Hessian is
// negative definite everywhere, so every Newton matrix needs delta_w > 0.
// Its local minimisers are the box's corners.
DenseNlp ConcaveBox() {
  const Eigen::Vector3d c(0.3, 0.5, 0.2);
  DenseNlp p;
  p.n = 3;
  p.m = 1;
  p.x_lo.assign(3, -1.0);
  p.x_hi.assign(3, 1.0);
  p.g_lo = {-kInfinity};
  p.g_hi = {2.0};
  p.x0 = {0.0, 0.0, 0.0};
  p.f = [=](const double* x) { return -(Eigen::Map<const Eigen::Vector3d>(x) - c).squaredNorm(); };
  p.grad = [=](const double* x, double* o) {
    Eigen::Map<Eigen::Vector3d> out(o);
    out = -2 * (Eigen::Map<const Eigen::Vector3d>(x) - c);
  };
  p.g = [](const double* x, double* o) { o[0] = x[0] + x[1] + x[2]; };
  p.jac = [](const double*, double* o) { o[0] = o[1] = o[2] = 1.0; };
  p.hess = [](const double*, double s, const double*, double* h) {
    Eigen::Map<Eigen::Matrix3d> out(h);
    out = -2 * s * Eigen::Matrix3d::Identity();
  };
  p.Finish();
  return p;
}

TEST(InteriorPoint, StartingFromTheLastPerturbationSavesFactorisationsWhereEveryStepNeedsOne) {
  const DenseNlp p = ConcaveBox();
  SolverOptions textbook;
  SolverOptions skipping = textbook;
  skipping.perturb_after_perturbed = true;
  const SolveResult a = MakeInteriorPointSolver()->Solve(p, textbook);
  const SolveResult b = MakeInteriorPointSolver()->Solve(p, skipping);
  ASSERT_TRUE(a.converged()) << ToString(a.status);
  ASSERT_TRUE(b.converged()) << ToString(b.status);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::abs(a.x[At(i)]), 1.0, 1e-6) << "not a corner";
    EXPECT_NEAR(b.x[At(i)], a.x[At(i)], 1e-6) << "another corner";
  }
  // The textbook order factorises unperturbed first on every iteration.
  EXPECT_GE(a.timing.factorizations, 2 * a.iterations);
  EXPECT_LT(b.timing.factorizations, a.timing.factorizations);
}

// acceptable_iterations = 1 ends a solve at its first acceptable point:
// HS071 passes one on its way, so the solve is shorter, and its point meets
// the acceptable tolerances though not the strict ones.
TEST(InteriorPoint, EndsAtTheFirstAcceptablePointWhenAskedTo) {
  const DenseNlp p = Hs071();
  SolverOptions strict;
  strict.bound_push = 1e-2;
  SolverOptions early = strict;
  early.acceptable_iterations = 1;
  const SolveResult a = MakeInteriorPointSolver()->Solve(p, strict);
  const SolveResult b = MakeInteriorPointSolver()->Solve(p, early);
  ASSERT_EQ(a.status, SolveStatus::kSolved);
  ASSERT_EQ(b.status, SolveStatus::kAcceptable);
  EXPECT_LT(b.iterations, a.iterations);
  EXPECT_LE(b.max_violation, 100 * strict.constraint_tolerance);
  EXPECT_NEAR(b.cost, a.cost, 1e-3 * std::abs(a.cost));
  std::string error;
  early.acceptable_iterations = 0;
  EXPECT_FALSE(early.IsValid(&error));
  EXPECT_NE(error.find("acceptable_iterations"), std::string::npos);
}

TEST(SolverOptions, RefusesABarrierUpdateThatDoesNotDecrease) {
  std::string error;
  SolverOptions options;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.barrier_decrease_factor = 1.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("barrier_decrease_factor"), std::string::npos) << error;
  options = SolverOptions{};
  options.barrier_decrease_power = 1.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("barrier_decrease_power"), std::string::npos) << error;
}

// min 1/2 x'Qx + q'x, A x = b, |x - c|^2 <= r^2, lo <= x <= hi: convex, so
// both backends must find the one optimum.
DenseNlp RandomConvex(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  const int n = 8, me = 2;
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n * n; ++i) a.data()[i] = normal(rng);
  const Eigen::MatrixXd q = a * a.transpose() / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd lin(n), centre(n), feasible(n);
  for (int i = 0; i < n; ++i) {
    lin[i] = 3 * normal(rng);
    feasible[i] = 0.3 * normal(rng);
    centre[i] = feasible[i] + 0.2 * normal(rng);
  }
  Eigen::MatrixXd eq(me, n);
  for (int i = 0; i < me * n; ++i) eq.data()[i] = normal(rng);
  const Eigen::VectorXd rhs = eq * feasible;
  const double radius2 = (feasible - centre).squaredNorm() + 0.5;
  DenseNlp p;
  p.n = n;
  p.m = me + 1;
  p.x_lo.assign(At(n), -1.0);
  p.x_hi.assign(At(n), 1.0);
  p.x_lo[0] = p.x_hi[0] = feasible[0];  // one fixed variable
  p.g_lo = {rhs[0], rhs[1], -kInfinity};
  p.g_hi = {rhs[0], rhs[1], radius2};
  p.x0.assign(feasible.data(), feasible.data() + n);
  p.f = [=](const double* x) {
    Eigen::Map<const Eigen::VectorXd> v(x, n);
    return 0.5 * v.dot(q * v) + lin.dot(v);
  };
  p.grad = [=](const double* x, double* o) {
    Eigen::Map<Eigen::VectorXd>(o, n) = q * Eigen::Map<const Eigen::VectorXd>(x, n) + lin;
  };
  p.g = [=](const double* x, double* o) {
    Eigen::Map<const Eigen::VectorXd> v(x, n);
    o[0] = eq.row(0).dot(v);
    o[1] = eq.row(1).dot(v);
    o[2] = (v - centre).squaredNorm();
  };
  p.jac = [=](const double* x, double* o) {
    Eigen::Map<const Eigen::VectorXd> v(x, n);
    for (int c = 0; c < n; ++c) {
      o[c] = eq(0, c);
      o[n + c] = eq(1, c);
      o[2 * n + c] = 2 * (v[c] - centre[c]);
    }
  };
  p.hess = [=](const double*, double s, const double* l, double* h) {
    Eigen::Map<Eigen::MatrixXd>(h, n, n) = s * q + 2 * l[2] * Eigen::MatrixXd::Identity(n, n);
  };
  p.Finish();
  return p;
}

TEST(InteriorPoint, AgreesWithIpoptOnRandomConvexPrograms) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const DenseNlp p = RandomConvex(seed);
    SolverOptions options;
    options.tolerance = 1e-8;
    const SolveResult ours = MakeInteriorPointSolver()->Solve(p, options);
    const SolveResult ipopt = MakeIpoptSolver()->Solve(p, options);
    ASSERT_TRUE(ipopt.converged()) << seed;
    ASSERT_TRUE(ours.converged()) << seed << ": " << ToString(ours.status);
    EXPECT_NEAR(ours.cost, ipopt.cost, 1e-6 * std::max(1.0, std::abs(ipopt.cost))) << seed;
    EXPECT_LT(ours.max_violation, 1e-8) << seed;
  }
}

// A solve stopped three quarters of the way goes on from its iterate, multipliers and
// barrier (what the NMPC does after a period out of time) about where it
// stopped; restarted from the same point at the default barrier with fresh
// multipliers it redoes the barrier sequence.
TEST(InteriorPoint, AStoppedSolveResumesFromItsBarrierAndMultipliers) {
  int whole = 0, resumed = 0, restarted = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    DenseNlp p = RandomConvex(seed);
    SolverOptions options;
    options.tolerance = 1e-8;
    const SolveResult full = MakeInteriorPointSolver()->Solve(p, options);
    ASSERT_TRUE(full.converged()) << seed;
    options.max_iterations = full.iterations * 3 / 4;
    const SolveResult stopped = MakeInteriorPointSolver()->Solve(p, options);
    ASSERT_EQ(stopped.status, SolveStatus::kIterationLimit) << seed;
    ASSERT_GT(stopped.barrier, 0.0) << seed;
    EXPECT_LT(stopped.barrier, options.initial_barrier) << seed;
    p.x0 = stopped.x;
    options.max_iterations = SolverOptions{}.max_iterations;
    const SolveResult fresh = MakeInteriorPointSolver()->Solve(p, options);
    options.initial_barrier = stopped.barrier;
    const SolveResult going_on = MakeInteriorPointSolver()->Solve(p, options, &stopped.multipliers);
    ASSERT_TRUE(going_on.converged() && fresh.converged()) << seed;
    EXPECT_NEAR(going_on.cost, full.cost, 1e-6 * std::max(1.0, std::abs(full.cost))) << seed;
    whole += full.iterations;
    resumed += stopped.iterations + going_on.iterations;
    restarted += stopped.iterations + fresh.iterations;
  }
  EXPECT_LT(resumed, restarted);
  EXPECT_LE(resumed, whole + whole / 5) << "restarted: " << restarted;
  std::printf("iterations over 20 programs: whole %d, resumed %d, restarted %d\n", whole, resumed, restarted);
}

// Advanced-step NMPC's correction: the same program started at its own
// solution, with its barrier, multipliers and objective scale, is solved
// at once; the scale is reported and taken as given.
TEST(InteriorPoint, ASolvedProgramStartedAtItsSolutionWithItsScaleEndsAtOnce) {
  int again = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    DenseNlp p = RandomConvex(seed);
    SolverOptions options;
    const SolveResult first = MakeInteriorPointSolver()->Solve(p, options);
    ASSERT_TRUE(first.converged()) << seed;
    ASSERT_GT(first.objective_scale, 0.0) << seed;
    ASSERT_LE(first.objective_scale, 1.0) << seed;
    p.x0 = first.x;
    options.initial_barrier = first.barrier;
    options.objective_scale = 0.5 * first.objective_scale;
    EXPECT_EQ(MakeInteriorPointSolver()->Solve(p, options, &first.multipliers).objective_scale, options.objective_scale);
    options.objective_scale = first.objective_scale;
    options.bound_push = 1e-9;
    const SolveResult second = MakeInteriorPointSolver()->Solve(p, options, &first.multipliers);
    ASSERT_TRUE(second.converged()) << seed;
    EXPECT_NEAR(second.cost, first.cost, 1e-6 * std::max(1.0, std::abs(first.cost))) << seed;
    again += second.iterations;
  }
  EXPECT_LE(again, 20 * 2);
}

TEST(InteriorPoint, ReportsTheIterationLimit) {
  const DenseNlp p = Hs071();
  SolverOptions options;
  options.max_iterations = 2;
  EXPECT_EQ(MakeInteriorPointSolver()->Solve(p, options).status, SolveStatus::kIterationLimit);
}

// Each iteration made slow (a 50 ms Hessian): with a cap of 2.6 iterations
// the solve stops before the third, which would end past the cap, instead
// of beginning it because the cap has not yet passed.
TEST(InteriorPoint, DoesNotBeginAnIterationThatWouldEndPastTheTimeCap) {
  DenseNlp p = Hs071();
  const auto fast = p.hess;
  p.hess = [fast](const double* x, double s, const double* l, double* h) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    fast(x, s, l, h);
  };
  SolverOptions options;
  options.max_cpu_time = 0.13;
  const SolveResult r = MakeInteriorPointSolver()->Solve(p, options);
  EXPECT_EQ(r.status, SolveStatus::kTimeLimit);
  EXPECT_GE(r.iterations, 1);
  EXPECT_LE(r.timing.total, options.max_cpu_time);
}

// Waechter & Biegler's (2000) example where interior-point methods with a
// line search stall: min x1 s.t. x1^2 - x2 - 1 = 0, x1 - x3 - 0.5 = 0,
// x2, x3 >= 0, from (-2, 1, 1); the solution is (1, 0, 0.5).
DenseNlp StallingExample() {
  DenseNlp p;
  p.n = 3;
  p.m = 2;
  p.x_lo = {-kInfinity, 0.0, 0.0};
  p.x_hi.assign(3, kInfinity);
  p.g_lo = {0.0, 0.0};
  p.g_hi = {0.0, 0.0};
  p.x0 = {-2.0, 1.0, 1.0};
  p.f = [](const double* x) { return x[0]; };
  p.grad = [](const double*, double* o) { o[0] = 1.0, o[1] = 0.0, o[2] = 0.0; };
  p.g = [](const double* x, double* o) {
    o[0] = x[0] * x[0] - x[1] - 1.0;
    o[1] = x[0] - x[2] - 0.5;
  };
  p.jac = [](const double* x, double* o) {
    o[0] = 2 * x[0], o[1] = -1.0, o[2] = 0.0;
    o[3] = 1.0, o[4] = 0.0, o[5] = -1.0;
  };
  p.hess = [](const double*, double, const double* l, double* h) {
    std::fill(h, h + 9, 0.0);
    h[0] = 2.0 * l[0];
  };
  p.Finish();
  return p;
}

TEST(InteriorPoint, RestorationPhaseTakesOverWhereTheLineSearchStalls) {
  // From (-2, 1, 1) the line search stalls on this example (steps of 1e-5
  // after 17 iterations; without a restoration phase the solve failed
  // there). The restoration phase minimises the violation from there and
  // finds its local minimiser x1 = -1 (violation 1.5): the program is
  // reported locally infeasible, not failed.
  DenseNlp p = StallingExample();
  const SolveResult stalled = MakeInteriorPointSolver()->Solve(p, SolverOptions{});
  EXPECT_GE(stalled.restorations, 1);
  EXPECT_EQ(stalled.status, SolveStatus::kInfeasible) << ToString(stalled.status);
  EXPECT_NEAR(stalled.x[0], -1.0, 1e-4);
  EXPECT_NEAR(stalled.max_violation, 1.5, 1e-4);
  // From the other side of the violation's local maximum (x1 = -0.5) the
  // solve reaches the solution (1, 0, 0.5).
  for (double x1 : {0.0, 0.5, 3.0}) {
    p.x0 = {x1, 1.0, 1.0};
    const SolveResult r = MakeInteriorPointSolver()->Solve(p, SolverOptions{});
    ASSERT_TRUE(r.converged()) << x1 << ": " << ToString(r.status);
    EXPECT_NEAR(r.x[0], 1.0, 1e-5) << x1;
    EXPECT_NEAR(r.x[2], 0.5, 1e-5) << x1;
  }
}

TEST(InteriorPoint, ALocallyInfeasibleProgramIsReportedSo) {
  // x^2 + y^2 <= 1 and x + y >= 3 have no common point.
  DenseNlp p;
  p.n = 2;
  p.m = 2;
  p.x_lo.assign(2, -kInfinity);
  p.x_hi.assign(2, kInfinity);
  p.g_lo = {-kInfinity, 3.0};
  p.g_hi = {1.0, kInfinity};
  p.x0 = {0.2, 0.1};
  p.f = [](const double* x) { return x[0] * x[0] + x[1]; };
  p.grad = [](const double* x, double* o) { o[0] = 2 * x[0], o[1] = 1.0; };
  p.g = [](const double* x, double* o) { o[0] = x[0] * x[0] + x[1] * x[1], o[1] = x[0] + x[1]; };
  p.jac = [](const double* x, double* o) { o[0] = 2 * x[0], o[1] = 2 * x[1], o[2] = 1.0, o[3] = 1.0; };
  p.hess = [](const double*, double s, const double* l, double* h) {
    h[0] = 2 * s + 2 * l[0], h[1] = 0.0, h[2] = 0.0, h[3] = 2 * l[0];
  };
  p.Finish();
  const SolveResult r = MakeInteriorPointSolver()->Solve(p, SolverOptions{});
  EXPECT_FALSE(r.converged());
  EXPECT_EQ(r.status, SolveStatus::kInfeasible) << ToString(r.status);
  EXPECT_GE(r.restorations, 1);
  EXPECT_GT(r.max_violation, 0.1);
}

TEST(SolverChoice, ByNameWithOursAsTheDefault) {
  EXPECT_EQ(MakeSolver("")->name(), "interior_point");
  EXPECT_EQ(MakeSolver("interior_point")->name(), "interior_point");
  EXPECT_EQ(MakeSolver("ipopt")->name(), "ipopt");
  EXPECT_THROW(MakeSolver("magic"), std::invalid_argument);
}

}  // namespace
}  // namespace coopmmr::solver
