#pragma once
// Simple bounds lo <= v <= hi (either side may be absent) and the barrier
// quantities an interior-point method needs of them. Used alike for the
// free variables and for the slacks of inequality rows.

#include <Eigen/Core>
#include <vector>

#include "coopmmr/solver/nlp.hpp"

namespace coopmmr::solver::detail {

struct Box {
  Eigen::VectorXd lo, hi;
  std::vector<char> has_lo, has_hi;
  int size() const { return static_cast<int>(lo.size()); }
  int num_bounds() const;
  void Resize(int n);
  /// Component i: bounds lo, hi (each absent beyond +-kInfinity / 10),
  /// stored multiplied by scale.
  void Set(int i, double lo, double hi, double scale = 1.0);
};

/// Bound multipliers z_L, z_U (zero where the side is absent).
struct BoxDuals {
  Eigen::VectorXd lo, hi;
  double L1() const { return lo.lpNorm<1>() + hi.lpNorm<1>(); }
};

/// v moved inside the box by push * max(1, |bound|), at most a fraction of
/// the width (Ipopt's bound_push / bound_frac).
void PushInside(const Box& box, double push, Eigen::VectorXd& v);
/// z_L / (v - lo) + z_U / (hi - v).
Eigen::VectorXd Sigma(const Box& box, const Eigen::VectorXd& v, const BoxDuals& z);
/// Gradient of -mu sum ln(v - lo) - mu sum ln(hi - v).
Eigen::VectorXd BarrierGradient(const Box& box, const Eigen::VectorXd& v, double mu);
/// -sum ln(v - lo) - sum ln(hi - v).
double LogBarrier(const Box& box, const Eigen::VectorXd& v);
/// Largest a in (0, 1] with v + a dv >= (1 - tau)(v - lo) from lo, likewise hi.
/// `limiting`, if given, receives the index whose bound sets a (-1 when a = 1).
double MaxPrimalStep(const Box& box, const Eigen::VectorXd& v, const Eigen::VectorXd& dv, double tau, int* limiting = nullptr);
/// Largest a in (0, 1] keeping z + a dz >= (1 - tau) z.
double MaxDualStep(const BoxDuals& z, const BoxDuals& dz, double tau);
/// Newton direction of the bound multipliers given the primal one.
BoxDuals DualDirection(const Box& box, const Eigen::VectorXd& v, const Eigen::VectorXd& dv, const BoxDuals& z, double mu);
/// max |gap_i z_i - mu| over present sides.
double ComplementarityError(const Box& box, const Eigen::VectorXd& v, const BoxDuals& z, double mu);
/// z_i kept within [mu / (kappa gap_i), kappa mu / gap_i] (Ipopt eq. 16).
void SafeguardDuals(const Box& box, const Eigen::VectorXd& v, double mu, double kappa, BoxDuals& z);
/// sum over present sides of gap_i z_i after steps a (primal) and a_z
/// (multipliers); a = a_z = 0 gives the current complementarity.
double ComplementaritySum(const Box& box, const Eigen::VectorXd& v, const Eigen::VectorXd& dv, double a,
                          const BoxDuals& z, const BoxDuals& dz, double a_z);
/// z_i = mu / gap_i: perfectly centred multipliers.
BoxDuals CentredDuals(const Box& box, const Eigen::VectorXd& v, double mu);

}  // namespace coopmmr::solver::detail
