#include "restoration_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coopmmr::solver::detail {

namespace {

std::size_t At(int i) { return static_cast<std::size_t>(i); }

}  // namespace

RestorationNlp::RestorationNlp(const Nlp& inner, std::vector<double> reference, double mu, double rho)
    : inner_(inner), reference_(std::move(reference)), rho_(rho), n_(inner.num_variables()), m_(inner.num_constraints()) {
  if (reference_.size() != At(n_)) throw std::invalid_argument("RestorationNlp: reference is not a point of the program");
  const double zeta = std::sqrt(std::max(mu, 0.0));
  for (double v : reference_) {
    const double d = std::min(1.0, 1.0 / std::max(1e-300, std::abs(v)));
    weight_.push_back(zeta * d * d);
  }
  std::vector<double> x_lo(At(n_)), x_hi(At(n_));
  g_lo_.resize(At(m_));
  g_hi_.resize(At(m_));
  inner_.Bounds(x_lo.data(), x_hi.data(), g_lo_.data(), g_hi_.data());
  jacobian_ = inner_.JacobianPattern();
  for (int r = 0; r < m_; ++r) {
    jacobian_.rows.insert(jacobian_.rows.end(), {r, r});
    jacobian_.cols.insert(jacobian_.cols.end(), {n_ + r, n_ + m_ + r});
  }
  hessian_ = inner_.HessianPattern();
  inner_hessian_size_ = hessian_.size();
  diagonal_.assign(At(n_), -1);
  for (int e = 0; e < hessian_.size(); ++e)
    if (hessian_.rows[At(e)] == hessian_.cols[At(e)]) diagonal_[At(hessian_.rows[At(e)])] = e;
  for (int i = 0; i < n_; ++i)
    if (diagonal_[At(i)] < 0) {
      diagonal_[At(i)] = hessian_.size();
      hessian_.rows.push_back(i);
      hessian_.cols.push_back(i);
    }
}

void RestorationNlp::Bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const {
  inner_.Bounds(x_lo, x_hi, g_lo, g_hi);
  std::fill(x_lo + n_, x_lo + n_ + 2 * m_, 0.0);
  std::fill(x_hi + n_, x_hi + n_ + 2 * m_, kInfinity);
}

// p and n take up each row's violation at x_R, so the start meets every row.
void RestorationNlp::InitialPoint(double* x) const {
  std::copy(reference_.begin(), reference_.end(), x);
  std::vector<double> g(At(m_));
  inner_.Constraints(reference_.data(), g.data());
  constexpr double kCushion = 1e-6;
  for (int r = 0; r < m_; ++r) {
    const double above = g[At(r)] - g_hi_[At(r)], below = g_lo_[At(r)] - g[At(r)];
    x[n_ + r] = std::max(0.0, above) + kCushion;
    x[n_ + m_ + r] = std::max(0.0, below) + kCushion;
  }
}

double RestorationNlp::Cost(const double* x) const {
  double f = 0.0;
  for (int r = 0; r < 2 * m_; ++r) f += rho_ * x[n_ + r];
  for (int i = 0; i < n_; ++i) {
    const double d = x[i] - reference_[At(i)];
    f += 0.5 * weight_[At(i)] * d * d;
  }
  return f;
}

void RestorationNlp::CostGradient(const double* x, double* gradient) const {
  for (int i = 0; i < n_; ++i) gradient[i] = weight_[At(i)] * (x[i] - reference_[At(i)]);
  std::fill(gradient + n_, gradient + n_ + 2 * m_, rho_);
}

void RestorationNlp::Constraints(const double* x, double* g) const {
  inner_.Constraints(x, g);
  for (int r = 0; r < m_; ++r) g[r] += -x[n_ + r] + x[n_ + m_ + r];
}

void RestorationNlp::JacobianValues(const double* x, double* values) const {
  inner_.JacobianValues(x, values);
  double* extra = values + inner_.JacobianPattern().size();
  for (int r = 0; r < m_; ++r) {
    extra[2 * r] = -1.0;
    extra[2 * r + 1] = 1.0;
  }
}

// The original constraints' curvature (no original cost) and the proximity term.
void RestorationNlp::HessianValues(const double* x, double sigma, const double* lambda, double* values) const {
  std::fill(values + inner_hessian_size_, values + hessian_.size(), 0.0);
  inner_.HessianValues(x, 0.0, lambda, values);
  for (int i = 0; i < n_; ++i) values[diagonal_[At(i)]] += sigma * weight_[At(i)];
}

}  // namespace coopmmr::solver::detail
