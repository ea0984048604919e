#include "coopmmr/verify/verify.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <boost/geometry/index/rtree.hpp>

#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::verify {

namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using geometry::Polygon;
using geometry::Vec2;
using Linestring = bg::model::linestring<Vec2>;
using scenario::BaseModel;
using scenario::RobotType;
using scenario::Scenario;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Independent models ---------------------------------------------------

struct Chain {
  std::vector<Eigen::Vector3d> points;  // mount, every frame origin, end effector
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();
};

// Homogeneous transforms, T = Tr(x,y,0) Rz(phi) Tr(mount) prod(Rz Tz Tx Rx) Tr(tool).
Chain DhChain(const RobotType& t, double x, double y, double phi, const double* q) {
  Eigen::Isometry3d T = Eigen::Translation3d(x, y, 0.0) * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()) *
                        Eigen::Translation3d(t.arm_mount);
  Chain c;
  c.points.push_back(T.translation());
  for (std::size_t j = 0; j < t.dh.size(); ++j) {
    const auto& r = t.dh[j];
    T = T * Eigen::AngleAxisd(q[j] + r.theta_offset, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(0, 0, r.d) *
        Eigen::Translation3d(r.a, 0, 0) * Eigen::AngleAxisd(r.alpha, Eigen::Vector3d::UnitX());
    c.points.push_back(T.translation());
  }
  T = T * Eigen::Translation3d(t.tool);
  c.points.push_back(T.translation());
  c.approach = T.linear().col(2);
  return c;
}

Eigen::VectorXd Derivative(BaseModel model, const Eigen::VectorXd& s, const Eigen::VectorXd& u) {
  Eigen::VectorXd d(s.size());
  const double c = std::cos(s[2]), sn = std::sin(s[2]);
  const int nb = model == BaseModel::kHolonomic ? 3 : 2;
  if (model == BaseModel::kHolonomic) {
    d[0] = c * u[0] - sn * u[1];
    d[1] = sn * u[0] + c * u[1];
    d[2] = u[2];
  } else {
    d[0] = u[0] * c;
    d[1] = u[0] * sn;
    d[2] = u[1];
  }
  d.tail(s.size() - 3) = u.tail(u.size() - nb);
  return d;
}

Eigen::VectorXd Rk4(BaseModel model, const Eigen::VectorXd& s, const Eigen::VectorXd& u, double h) {
  const Eigen::VectorXd a = Derivative(model, s, u);
  const Eigen::VectorXd b = Derivative(model, s + 0.5 * h * a, u);
  const Eigen::VectorXd c = Derivative(model, s + 0.5 * h * b, u);
  const Eigen::VectorXd d = Derivative(model, s + h * c, u);
  return s + h / 6.0 * (a + 2.0 * b + 2.0 * c + d);
}

// ---- Reading rows ---------------------------------------------------------

struct RobotColumns {
  int state = 0, input = 0;  // first column of each
};

struct Sample {
  double t = 0.0;
  double ox = 0, oy = 0, oz = 0, oyaw = 0;
  std::vector<Eigen::VectorXd> states, inputs;
};

Sample Decode(const Scenario& s, const std::vector<RobotColumns>& cols, const std::vector<double>& row) {
  Sample out;
  out.t = row[0];
  out.ox = row[1];
  out.oy = row[2];
  out.oz = row[3];
  out.oyaw = row[4];
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotType& t = s.robots[i].type;
    out.states.push_back(Eigen::Map<const Eigen::VectorXd>(row.data() + cols[i].state, 3 + t.num_joints()));
    out.inputs.push_back(Eigen::Map<const Eigen::VectorXd>(row.data() + cols[i].input, t.num_inputs()));
  }
  return out;
}

// ---- Bodies -----------------------------------------------------------------

struct Bodies {
  std::vector<Polygon> polygons;      // base rectangles (one per robot, in order), then the object
  std::vector<Linestring> arms;       // ground projections of the links
};

Polygon Place(const std::vector<Vec2>& local, double x, double y, double yaw) {
  const Eigen::Rotation2Dd r(yaw);
  std::vector<Vec2> world;
  for (const Vec2& p : local) world.push_back(Vec2(x, y) + r * p);
  return geometry::ToPolygon(world);
}

Bodies BodiesOf(const Scenario& s, const Sample& m) {
  Bodies b;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotType& t = s.robots[i].type;
    const Eigen::VectorXd& x = m.states[i];
    const double hl = 0.5 * t.base_length, hw = 0.5 * t.base_width;
    b.polygons.push_back(Place({{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}}, x[0], x[1], x[2]));
    const Chain c = DhChain(t, x[0], x[1], x[2], x.data() + 3);
    Linestring arm;
    for (const auto& p : c.points) {
      const Vec2 g(p.x(), p.y());
      if (arm.empty() || (arm.back() - g).norm() > 1e-12) arm.push_back(g);
    }
    if (arm.size() == 1) arm.push_back(arm.front());
    b.arms.push_back(arm);
  }
  b.polygons.push_back(Place(s.object.footprint, m.ox, m.oy, m.oyaw));
  return b;
}

// Distance from a body to the workspace border (negative: outside).
template <class Points>
double BorderMargin(const geometry::Box& box, const Points& pts) {
  double m = kInf;
  for (const Vec2& p : pts)
    m = std::min({m, p.x() - box.min_corner().x(), box.max_corner().x() - p.x(), p.y() - box.min_corner().y(),
                  box.max_corner().y() - p.y()});
  return m;
}

// Distance between two bodies; 0 when they touch or overlap.
template <class A, class B>
double Gap(const A& a, const B& b) {
  return bg::intersects(a, b) ? 0.0 : bg::distance(a, b);
}

// The static obstacles' boxes in an R-tree, visited nearest first: a body's
// gap to the obstacles is the least over them, and no obstacle whose box is
// farther than the least gap found so far can be nearer (a polygon is never
// nearer than its box). Exact; ties go to the lower obstacle index, as a scan
// in order would.
class NearestObstacles {
 public:
  explicit NearestObstacles(const std::vector<Polygon>& obstacles) : obstacles_(obstacles) {
    std::vector<std::pair<geometry::Box, std::size_t>> boxes;
    for (std::size_t i = 0; i < obstacles.size(); ++i) boxes.push_back({bg::return_envelope<geometry::Box>(obstacles[i]), i});
    index_ = decltype(index_)(boxes.begin(), boxes.end());
  }
  template <typename Body>
  double Gap(const Body& body, std::size_t& which) const {
    double best = kInf;
    which = obstacles_.size();
    const auto box = bg::return_envelope<geometry::Box>(body);
    for (auto it = index_.qbegin(bgi::nearest(box, static_cast<unsigned>(obstacles_.size()))); it != index_.qend(); ++it) {
      if (bg::distance(box, it->first) > best) break;
      const double g = verify::Gap(body, obstacles_[it->second]);
      if (g < best || (g == best && it->second < which)) {
        best = g;
        which = it->second;
      }
    }
    return best;
  }

 private:
  const std::vector<Polygon>& obstacles_;
  bgi::rtree<std::pair<geometry::Box, std::size_t>, bgi::rstar<16>> index_;
};

struct Worst {
  double value = kInf;
  std::string where;
  void Update(double v, const std::string& w) {
    if (v < value) {
      value = v;
      where = w;
    }
  }
};

// Interpolates between rows: robots by RK4 with the row's input (their
// true motion), the object linearly (it is carried rigidly).
Sample Between(const Scenario& s, const Sample& a, const Sample& b, double fraction) {
  Sample m = a;
  const double h = fraction * s.planner.dt;
  m.t = a.t + h;
  for (std::size_t i = 0; i < s.robots.size(); ++i) m.states[i] = Rk4(s.robots[i].type.base_model, a.states[i], a.inputs[i], h);
  m.ox += fraction * (b.ox - a.ox);
  m.oy += fraction * (b.oy - a.oy);
  m.oz += fraction * (b.oz - a.oz);
  m.oyaw += fraction * std::remainder(b.oyaw - a.oyaw, 2 * M_PI);
  return m;
}

std::string Fmt(double v) { return fmt::format("{:.3g}", v); }

}  // namespace

TrajectoryTable ReadTrajectoryCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  TrajectoryTable t;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (t.header.empty()) {
      t.header = cells;
      continue;
    }
    if (cells.size() != t.header.size())
      throw std::runtime_error(fmt::format("{}:{}: {} values, the header has {}", path, number, cells.size(), t.header.size()));
    std::vector<double> row;
    for (const auto& c : cells) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (end == c.c_str() || *end != 0 || !std::isfinite(v))
        throw std::runtime_error(fmt::format("{}:{}: '{}' is not a finite number", path, number, c));
      row.push_back(v);
    }
    t.rows.push_back(std::move(row));
  }
  if (t.header.empty()) throw std::runtime_error(path + ": empty file");
  return t;
}

std::vector<std::string> ExpectedColumns(const Scenario& s) {
  std::vector<std::string> c = {"t", "obj_x", "obj_y", "obj_z", "obj_yaw"};
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const std::string r = fmt::format("r{}_", i + 1);
    const RobotType& t = s.robots[i].type;
    for (const char* n : {"x", "y", "phi"}) c.push_back(r + n);
    for (int j = 1; j <= t.num_joints(); ++j) c.push_back(fmt::format("{}q{}", r, j));
    if (t.base_model == BaseModel::kHolonomic) {
      for (const char* n : {"vx", "vy", "omega"}) c.push_back(r + n);
    } else {
      for (const char* n : {"v", "omega"}) c.push_back(r + n);
    }
    for (int j = 1; j <= t.num_joints(); ++j) c.push_back(fmt::format("{}dq{}", r, j));
  }
  return c;
}

bool VerifyReport::ok() const {
  return std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.ok; });
}

std::string VerifyReport::Table() const {
  std::string out = fmt::format("{:<28} {:<6} {:>12}  {:<22} {}\n", "check", "result", "worst", "limit", "where");
  for (const Check& c : checks)
    out += fmt::format("{:<28} {:<6} {:>12}  {:<22} {}\n", c.name, c.ok ? "ok" : "FAIL", Fmt(c.value), c.limit, c.where);
  out += ok() ? "all checks hold\n" : "some checks FAILED\n";
  return out;
}

VerifyReport VerifyRun(const Scenario& s, const TrajectoryTable& table, const VerifyOptions& options) {
  const std::vector<std::string> expected = ExpectedColumns(s);
  if (table.header != expected) {
    std::size_t i = 0;
    while (i < std::min(expected.size(), table.header.size()) && table.header[i] == expected[i]) ++i;
    throw std::runtime_error(fmt::format("trajectory columns differ from the scenario's at column {} (expected '{}', found '{}')",
                                         i + 1, i < expected.size() ? expected[i] : "<end>",
                                         i < table.header.size() ? table.header[i] : "<end>"));
  }
  if (table.rows.empty()) throw std::runtime_error("trajectory has no rows");
  std::vector<RobotColumns> cols;
  int c = 5;
  for (const auto& r : s.robots) {
    RobotColumns rc;
    rc.state = c;
    rc.input = c + 3 + r.type.num_joints();
    c = rc.input + r.type.num_inputs();
    cols.push_back(rc);
  }
  std::vector<Sample> rows;
  for (const auto& r : table.rows) rows.push_back(Decode(s, cols, r));

  VerifyReport rep;
  const double dt = s.planner.dt;
  Worst time, rk4, limits, grasp, approach, statics, dynamics, bases;
  std::vector<Polygon> obstacles;
  for (const auto& o : s.static_obstacles) obstacles.push_back(geometry::ToPolygon(o));
  const NearestObstacles nearest(obstacles);

  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Sample& m = rows[k];
    RowMeasure measure{m.t, kInf, kInf, 0.0};
    const std::string at = fmt::format("t = {:.2f} s", m.t);
    time.Update(-std::abs(m.t - static_cast<double>(k) * dt), at);
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const RobotType& t = s.robots[i].type;
      const std::string who = fmt::format("robot {}, {}", i + 1, at);
      // Limits.
      for (int j = 0; j < t.num_joints(); ++j) {
        const auto& lim = t.joint_limits[static_cast<std::size_t>(j)];
        const double q = m.states[i][3 + j];
        limits.Update(std::min(q - lim.lo, lim.hi - q), who + fmt::format(", q{}", j + 1));
      }
      const int nb = t.num_base_inputs();
      for (int u = 0; u < t.num_inputs(); ++u) {
        const scenario::Interval& lim = u >= nb ? t.joint_velocity : (u == nb - 1 ? t.omega : t.v);
        const double v = m.inputs[i][u];
        limits.Update(std::min(v - lim.lo, lim.hi - v), who + fmt::format(", input {}", u + 1));
      }
      // Grasp.
      const Chain chain = DhChain(t, m.states[i][0], m.states[i][1], m.states[i][2], m.states[i].data() + 3);
      const Eigen::Vector3d gp = Eigen::Vector3d(m.ox, m.oy, m.oz) +
                                 Eigen::AngleAxisd(m.oyaw, Eigen::Vector3d::UnitZ()) * s.robots[i].grasp_position;
      const double dir = m.oyaw + s.robots[i].grasp_yaw;
      const Eigen::Vector3d gd(std::cos(dir), std::sin(dir), 0.0);
      grasp.Update(-(chain.points.back() - gp).norm(), who);
      measure.grasp_error = std::max(measure.grasp_error, (chain.points.back() - gp).norm());
      approach.Update(-std::acos(std::clamp(chain.approach.dot(gd), -1.0, 1.0)), who);
      // RK4 image of the previous row.
      if (k > 0) {
        const Eigen::VectorXd image = Rk4(t.base_model, rows[k - 1].states[i], rows[k - 1].inputs[i], dt);
        rk4.Update(-(image - m.states[i]).cwiseAbs().maxCoeff(), who);
      }
    }
    // Collisions at the row and between it and the next.
    const int sub = k + 1 < rows.size() ? options.substeps : 1;
    for (int q = 0; q < sub; ++q) {
      const Sample here = q == 0 ? m : Between(s, m, rows[k + 1], static_cast<double>(q) / sub);
      const std::string when = fmt::format("t = {:.3f} s", here.t);
      const Bodies b = BodiesOf(s, here);
      auto body_name = [&](std::size_t p) {
        return p < s.robots.size() ? fmt::format("base {}", p + 1) : std::string("object");
      };
      auto static_at = [&](double v, const std::string& where) {
        statics.Update(v, where);
        measure.static_margin = std::min(measure.static_margin, v);
      };
      auto dynamic_at = [&](double v, const std::string& where) {
        dynamics.Update(v, where);
        measure.dynamic_margin = std::min(measure.dynamic_margin, v);
      };
      std::size_t o = 0;
      for (std::size_t p = 0; p < b.polygons.size(); ++p) {
        static_at(BorderMargin(s.workspace, b.polygons[p].outer()), body_name(p) + " to border, " + when);
        if (const double g = nearest.Gap(b.polygons[p], o); o < obstacles.size())
          static_at(g, fmt::format("{} to obstacle {}, {}", body_name(p), o + 1, when));
        for (const auto& d : s.dynamic_obstacles)
          dynamic_at(bg::distance(d.PositionAt(here.t), b.polygons[p]) - d.radius,
                          fmt::format("{} to {}, {}", body_name(p), d.name, when));
      }
      for (std::size_t a = 0; a < b.arms.size(); ++a) {
        const std::string arm = fmt::format("arm {}", a + 1);
        static_at(BorderMargin(s.workspace, b.arms[a]), arm + " to border, " + when);
        if (const double g = nearest.Gap(b.arms[a], o); o < obstacles.size())
          static_at(g, fmt::format("{} to obstacle {}, {}", arm, o + 1, when));
        for (const auto& d : s.dynamic_obstacles)
          dynamic_at(bg::distance(d.PositionAt(here.t), b.arms[a]) - d.radius, fmt::format("{} to {}, {}", arm, d.name, when));
      }
      for (std::size_t i = 0; i < s.robots.size(); ++i)
        for (std::size_t j = i + 1; j < s.robots.size(); ++j)
          bases.Update(Gap(b.polygons[i], b.polygons[j]), fmt::format("bases {} and {}, {}", i + 1, j + 1, when));
    }
    rep.rows.push_back(measure);
  }
  const Sample& last = rows.back();
  const double to_goal = std::hypot(last.ox - s.object.goal.x, last.oy - s.object.goal.y);

  auto add = [&](const std::string& name, bool ok, double v, const std::string& limit, const std::string& where) {
    rep.checks.push_back({name, ok, v, limit, where});
  };
  add("times are k dt", -time.value <= 1e-9, -time.value, "<= 1e-9 s", time.where);
  add("states = RK4(previous row)", rows.size() < 2 || -rk4.value <= options.rk4_tolerance, rows.size() < 2 ? 0.0 : -rk4.value,
      fmt::format("<= {}", options.rk4_tolerance), rk4.where);
  add("joint and input limits", limits.value >= -options.limit_tolerance, limits.value, ">= 0 (slack)", limits.where);
  add("grasp position error (m)", -grasp.value <= options.grasp_tolerance, -grasp.value,
      fmt::format("<= {} m", options.grasp_tolerance), grasp.where);
  add("approach axis error (rad)", -approach.value <= options.approach_tolerance, -approach.value,
      fmt::format("<= {} rad", options.approach_tolerance), approach.where);
  add("static margin (m)", statics.value > 0.0, statics.value, "> 0 m", statics.where);
  if (!s.dynamic_obstacles.empty())
    add("dynamic margin (m)", dynamics.value > 0.0, dynamics.value, "> 0 m", dynamics.where);
  if (s.robots.size() > 1) add("base separation (m)", bases.value > 0.0, bases.value, "> 0 m", bases.where);
  add("object at the goal (m)", to_goal <= s.planner.goal_tolerance + 1e-9, to_goal,
      fmt::format("<= {} m", s.planner.goal_tolerance), fmt::format("t = {:.2f} s", last.t));
  rep.min_static_margin = statics.value;
  rep.min_dynamic_margin = s.dynamic_obstacles.empty() ? kInf : dynamics.value;
  rep.min_base_separation = s.robots.size() > 1 ? bases.value : kInf;
  rep.max_grasp_error = -grasp.value;
  rep.max_approach_error = -approach.value;
  rep.max_rk4_error = rows.size() < 2 ? 0.0 : -rk4.value;
  return rep;
}

}  // namespace coopmmr::verify
