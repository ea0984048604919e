#include "box.hpp"

#include <algorithm>
#include <cmath>

namespace coopmmr::solver::detail {

namespace {
std::size_t At(int i) { return static_cast<std::size_t>(i); }
}  // namespace

int Box::num_bounds() const {
  int n = 0;
  for (int i = 0; i < size(); ++i) n += has_lo[At(i)] + has_hi[At(i)];
  return n;
}

void Box::Resize(int n) {
  lo = Eigen::VectorXd::Zero(n);
  hi = Eigen::VectorXd::Zero(n);
  has_lo.assign(At(n), 0);
  has_hi.assign(At(n), 0);
}

void Box::Set(int i, double l, double h, double scale) {
  has_lo[At(i)] = l > -0.1 * kInfinity;
  has_hi[At(i)] = h < 0.1 * kInfinity;
  lo[i] = scale * l;
  hi[i] = scale * h;
}

void PushInside(const Box& box, double push, Eigen::VectorXd& v) {
  for (int i = 0; i < box.size(); ++i) {
    const bool l = box.has_lo[At(i)], h = box.has_hi[At(i)];
    double lo_push = 0.0, hi_push = 0.0;
    if (l) lo_push = push * std::max(1.0, std::abs(box.lo[i]));
    if (h) hi_push = push * std::max(1.0, std::abs(box.hi[i]));
    if (l && h) {
      const double width = box.hi[i] - box.lo[i];
      lo_push = std::min(lo_push, push * width);
      hi_push = std::min(hi_push, push * width);
    }
    if (l) v[i] = std::max(v[i], box.lo[i] + lo_push);
    if (h) v[i] = std::min(v[i], box.hi[i] - hi_push);
  }
}

Eigen::VectorXd Sigma(const Box& box, const Eigen::VectorXd& v, const BoxDuals& z) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(box.size());
  for (int i = 0; i < box.size(); ++i) {
    if (box.has_lo[At(i)]) s[i] += z.lo[i] / (v[i] - box.lo[i]);
    if (box.has_hi[At(i)]) s[i] += z.hi[i] / (box.hi[i] - v[i]);
  }
  return s;
}

Eigen::VectorXd BarrierGradient(const Box& box, const Eigen::VectorXd& v, double mu) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(box.size());
  for (int i = 0; i < box.size(); ++i) {
    if (box.has_lo[At(i)]) g[i] -= mu / (v[i] - box.lo[i]);
    if (box.has_hi[At(i)]) g[i] += mu / (box.hi[i] - v[i]);
  }
  return g;
}

double LogBarrier(const Box& box, const Eigen::VectorXd& v) {
  double b = 0.0;
  for (int i = 0; i < box.size(); ++i) {
    if (box.has_lo[At(i)]) b -= std::log(v[i] - box.lo[i]);
    if (box.has_hi[At(i)]) b -= std::log(box.hi[i] - v[i]);
  }
  return b;
}

double MaxPrimalStep(const Box& box, const Eigen::VectorXd& v, const Eigen::VectorXd& dv, double tau, int* limiting) {
  double a = 1.0;
  int index = -1;
  auto limit = [&](double step, int i) {
    if (step < a) {
      a = step;
      index = i;
    }
  };
  for (int i = 0; i < box.size(); ++i) {
    if (box.has_lo[At(i)] && dv[i] < 0) limit(-tau * (v[i] - box.lo[i]) / dv[i], i);
    if (box.has_hi[At(i)] && dv[i] > 0) limit(tau * (box.hi[i] - v[i]) / dv[i], i);
  }
  if (limiting) *limiting = index;
  return a;
}

double MaxDualStep(const BoxDuals& z, const BoxDuals& dz, double tau) {
  double a = 1.0;
  for (Eigen::Index i = 0; i < z.lo.size(); ++i) {
    if (dz.lo[i] < 0 && z.lo[i] > 0) a = std::min(a, -tau * z.lo[i] / dz.lo[i]);
    if (dz.hi[i] < 0 && z.hi[i] > 0) a = std::min(a, -tau * z.hi[i] / dz.hi[i]);
  }
  return a;
}

BoxDuals DualDirection(const Box& box, const Eigen::VectorXd& v, const Eigen::VectorXd& dv, const BoxDuals& z,
                       double mu) {
  BoxDuals d{Eigen::VectorXd::Zero(box.size()), Eigen::VectorXd::Zero(box.size())};
  for (int i = 0; i < box.size(); ++i) {
    if (box.has_lo[At(i)]) {
      const double gap = v[i] - box.lo[i];
      d.lo[i] = (mu - z.lo[i] * dv[i]) / gap - z.lo[i];
    }
    if (box.has_hi[At(i)]) {
      const double gap = box.hi[i] - v[i];
      d.hi[i] = (mu + z.hi[i] * dv[i]) / gap - z.hi[i];
    }
  }
  return d;
}

double ComplementarityError(const Box& box, const Eigen::VectorXd& v, const BoxDuals& z, double mu) {
  double e = 0.0;
  for (int i = 0; i < box.size(); ++i) {
    if (box.has_lo[At(i)]) e = std::max(e, std::abs((v[i] - box.lo[i]) * z.lo[i] - mu));
    if (box.has_hi[At(i)]) e = std::max(e, std::abs((box.hi[i] - v[i]) * z.hi[i] - mu));
  }
  return e;
}

void SafeguardDuals(const Box& box, const Eigen::VectorXd& v, double mu, double kappa, BoxDuals& z) {
  for (int i = 0; i < box.size(); ++i) {
    if (box.has_lo[At(i)]) {
      const double gap = v[i] - box.lo[i];
      z.lo[i] = std::clamp(z.lo[i], mu / (kappa * gap), kappa * mu / gap);
    }
    if (box.has_hi[At(i)]) {
      const double gap = box.hi[i] - v[i];
      z.hi[i] = std::clamp(z.hi[i], mu / (kappa * gap), kappa * mu / gap);
    }
  }
}

double ComplementaritySum(const Box& box, const Eigen::VectorXd& v, const Eigen::VectorXd& dv, double a,
                          const BoxDuals& z, const BoxDuals& dz, double a_z) {
  double sum = 0.0;
  for (int i = 0; i < box.size(); ++i) {
    if (box.has_lo[At(i)]) sum += (v[i] + a * dv[i] - box.lo[i]) * (z.lo[i] + a_z * dz.lo[i]);
    if (box.has_hi[At(i)]) sum += (box.hi[i] - v[i] - a * dv[i]) * (z.hi[i] + a_z * dz.hi[i]);
  }
  return sum;
}

BoxDuals CentredDuals(const Box& box, const Eigen::VectorXd& v, double mu) {
  BoxDuals z{Eigen::VectorXd::Zero(box.size()), Eigen::VectorXd::Zero(box.size())};
  for (int i = 0; i < box.size(); ++i) {
    if (box.has_lo[At(i)]) z.lo[i] = mu / (v[i] - box.lo[i]);
    if (box.has_hi[At(i)]) z.hi[i] = mu / (box.hi[i] - v[i]);
  }
  return z;
}

}  // namespace coopmmr::solver::detail
