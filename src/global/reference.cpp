#include "coopmmr/global/reference.hpp"

#include <algorithm>
#include <cmath>

namespace coopmmr::global {
namespace {

// Largest stretch [from, from + t (to - from)], t in [0, 1], of the segment
// inside P, given that `from` is inside: the parameter t.
double ReachInside(const geometry::HPolygon& p, const Vec2& from, const Vec2& to) {
  double t = 1.0;
  const Vec2 d = to - from;
  for (Eigen::Index r = 0; r < p.A().rows(); ++r) {
    const double ad = p.A().row(r).dot(d);
    if (ad <= 0) continue;
    const double slack = p.b()[r] - p.A().row(r).dot(from);
    t = std::min(t, std::max(0.0, slack) / ad);
  }
  return t;
}

constexpr int kDenseSteps = 32;  // chords per quadratic piece for the arc-length table

}  // namespace

Reference BuildReference(const std::vector<Vec2>& path, const std::vector<geometry::HPolygon>& regions,
                         double v_op, double dt) {
  Reference ref;
  ref.v_op = v_op;
  ref.dt = dt;
  const std::size_t k = path.size() - 1;
  ref.control_points.push_back(path.front());
  Vec2 cursor = path.front();
  for (std::size_t i = 1; i < k; ++i) {
    const Vec2& w = path[i];
    const double before = (w - path[i - 1]).norm();
    const double after = (path[i + 1] - w).norm();
    // Back along segment i-1 inside region i; forward along segment i inside region i-1.
    const double back = before * ReachInside(regions[i], w, path[i - 1]);
    const double fwd = after * ReachInside(regions[i - 1], w, path[i + 1]);
    const double l = std::min({back, fwd, 0.5 * before, 0.5 * after});
    if (l < 1e-9) {  // the regions only touch at w: keep the corner
      ref.pieces.push_back({cursor, 0.5 * (cursor + w), w});
      ref.control_points.push_back(w);
      cursor = w;
      continue;
    }
    const Vec2 e = w + l * (path[i - 1] - w) / before;
    const Vec2 x = w + l * (path[i + 1] - w) / after;
    ref.pieces.push_back({cursor, 0.5 * (cursor + e), e});
    ref.pieces.push_back({e, w, x});
    ref.control_points.insert(ref.control_points.end(), {e, w, x});
    cursor = x;
  }
  ref.pieces.push_back({cursor, 0.5 * (cursor + path.back()), path.back()});
  ref.control_points.push_back(path.back());

  // Arc-length table over a dense polyline of the curve; its chords stay in
  // each piece's triangle.
  std::vector<Vec2> dense{ref.pieces.front().p0};
  for (const QuadraticBezier& q : ref.pieces)
    for (int j = 1; j <= kDenseSteps; ++j) dense.push_back(q.At(static_cast<double>(j) / kDenseSteps));
  std::vector<double> arc{0.0};
  for (std::size_t j = 1; j < dense.size(); ++j) arc.push_back(arc.back() + (dense[j] - dense[j - 1]).norm());
  ref.length = arc.back();
  const double step = v_op * dt;
  const auto n = static_cast<std::size_t>(std::ceil(ref.length / step - 1e-9));
  std::size_t j = 1;
  for (std::size_t s = 0; s <= n; ++s) {
    const double target = std::min(step * static_cast<double>(s), ref.length);
    while (j + 1 < arc.size() && arc[j] < target) ++j;
    const double span = arc[j] - arc[j - 1];
    const double u = span > 0 ? std::clamp((target - arc[j - 1]) / span, 0.0, 1.0) : 1.0;
    ref.samples.push_back(dense[j - 1] + u * (dense[j] - dense[j - 1]));
  }
  ref.samples.back() = path.back();
  return ref;
}

Vec2 Reference::PositionAt(double t) const {
  if (samples.empty()) return Vec2::Zero();
  const double k = t / dt;
  if (k <= 0) return samples.front();
  const auto i = static_cast<std::size_t>(std::floor(k));
  if (i + 1 >= samples.size()) return samples.back();
  const double u = k - static_cast<double>(i);
  return (1 - u) * samples[i] + u * samples[i + 1];
}

}  // namespace coopmmr::global
