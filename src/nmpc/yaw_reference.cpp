#include "coopmmr/nmpc/yaw_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "coopmmr/nmpc/static_discs.hpp"

namespace coopmmr::nmpc {

namespace {

std::size_t At(int i) { return static_cast<std::size_t>(i); }

// Weight of a metre of violation against one grid step of rotation: fitting
// comes first, turning only as much as fitting needs.
constexpr double kViolationWeight = 1e3;

}  // namespace

bool YawReferenceOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (yaw_bins < 4) return fail("yaw_bins must be >= 4");
  if (!(max_yaw_rate > 0) || !std::isfinite(max_yaw_rate)) return fail("max_yaw_rate must be > 0");
  if (!(desired_clearance >= 0) || !std::isfinite(desired_clearance)) return fail("desired_clearance must be >= 0");
  return true;
}

double RigidFormation::Violation(const geometry::HPolygon& region, const Vec2& p, double yaw) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t d = 0; d < centres.size(); ++d) {
    const Vec2 w(p.x() + c * centres[d].x() - s * centres[d].y(), p.y() + s * centres[d].x() + c * centres[d].y());
    worst = std::max(worst, region.MaxViolation(w) + radii[d] + d_safe);
  }
  return worst;
}

double RigidFormation::Radius() const {
  double r = 0.0;
  for (std::size_t i = 0; i < centres.size(); ++i) r = std::max(r, centres[i].norm() + radii[i]);
  return r;
}

RigidFormation MakeRigidFormation(const FormationModel& model, const FormationState& nominal) {
  RigidFormation f;
  f.d_safe = model.d_safe;
  const double c = std::cos(nominal.object.yaw), s = std::sin(nominal.object.yaw);
  const Vec2 o = nominal.object.xy();
  for (const StaticDisc& d : StaticDiscs(model, nominal)) {
    const Vec2 r = d.centre - o;
    f.centres.emplace_back(c * r.x() + s * r.y(), -s * r.x() + c * r.y());
    f.radii.push_back(d.radius);
  }
  return f;
}

std::vector<double> FittingYaws(const RigidFormation& formation, const std::vector<Vec2>& samples,
                                const std::vector<geometry::HPolygon>& regions,
                                const std::vector<int>& sample_region, double start_yaw, double dt,
                                const YawReferenceOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("FittingYaws: " + error);
  if (samples.size() != sample_region.size() || regions.empty() || !(dt > 0))
    throw std::invalid_argument("FittingYaws: one region per sample, at least one region and dt > 0");
  if (samples.empty()) return {};
  const int bins = options.yaw_bins, count = static_cast<int>(samples.size());
  const double step = 2.0 * std::numbers::pi / bins;
  // The grid moves by one bin at most every `stride` samples: the rate limit.
  const int stride = std::max(1, static_cast<int>(std::ceil(step / (options.max_yaw_rate * dt))));
  std::vector<int> nodes;  // the samples the programme decides at
  for (int j = 0; j < count; j += stride) nodes.push_back(j);
  if (nodes.back() != count - 1) nodes.push_back(count - 1);

  auto fit_cost = [&](int j, int b) {
    const int home = sample_region[At(j)];
    double best = std::numeric_limits<double>::infinity();
    for (int r = std::max(0, home - 1); r <= std::min(static_cast<int>(regions.size()) - 1, home + 1); ++r) {
      if (r != home && !regions[At(r)].Contains(samples[At(j)])) continue;
      best = std::min(best, formation.Violation(regions[At(r)], samples[At(j)], start_yaw + b * step));
    }
    return kViolationWeight * std::max(0.0, best + options.desired_clearance);
  };
  const double inf = std::numeric_limits<double>::infinity();
  // cost[n][b]: the least sum up to node n ending at bin b; from[n][b]: the bin before.
  std::vector<std::vector<double>> cost(nodes.size(), std::vector<double>(At(bins), inf));
  std::vector<std::vector<int>> from(nodes.size(), std::vector<int>(At(bins), 0));
  cost[0][0] = fit_cost(nodes[0], 0);
  for (std::size_t n = 1; n < nodes.size(); ++n)
    for (int b = 0; b < bins; ++b) {
      double best = inf;
      for (int d = -1; d <= 1; ++d) {
        const int prev = (b - d + bins) % bins;
        const double c = cost[n - 1][At(prev)] + std::abs(d);
        if (c < best) {
          best = c;
          from[n][At(b)] = d;
        }
      }
      if (best < inf) cost[n][At(b)] = best + fit_cost(nodes[n], b);
    }
  // Walk back from the cheapest end, then unwrap: each node's yaw is the
  // previous one's plus its move, so the angles stay continuous.
  std::vector<int> move(nodes.size(), 0);
  int b = static_cast<int>(std::min_element(cost.back().begin(), cost.back().end()) - cost.back().begin());
  for (std::size_t n = nodes.size() - 1; n > 0; --n) {
    move[n] = from[n][At(b)];
    b = (b - move[n] + bins) % bins;
  }
  std::vector<double> node_yaw(nodes.size(), start_yaw);
  for (std::size_t n = 1; n < nodes.size(); ++n) node_yaw[n] = node_yaw[n - 1] + move[n] * step;
  std::vector<double> yaw(At(count), start_yaw);
  for (std::size_t n = 0; n + 1 < nodes.size(); ++n)
    for (int j = nodes[n]; j <= nodes[n + 1]; ++j) {
      const double t = static_cast<double>(j - nodes[n]) / (nodes[n + 1] - nodes[n]);
      yaw[At(j)] = node_yaw[n] + t * (node_yaw[n + 1] - node_yaw[n]);
    }
  return yaw;
}

}  // namespace coopmmr::nmpc
