#include "coopmmr/scenario/load.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>

#include <cmath>
#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::scenario {

ScenarioError::ScenarioError(std::string file, std::string field, int line, std::string message)
    : std::runtime_error(fmt::format("{}:{}: {}: {}", file, line, field.empty() ? "(document)" : field, message)),
      file_(std::move(file)),
      field_(std::move(field)),
      message_(std::move(message)),
      line_(line) {}

namespace {

using geometry::Vec2;

constexpr int kMaxJoints = 13;  // the kinematics' derivatives have a fixed capacity
constexpr int kMaxHorizonSteps = 1000;  // N_h: one NLP has about N_h * robots * 20 variables
constexpr double kMaxRunSteps = 1e6;    // trajectory rows

int LineOf(const YAML::Node& node) { return node.IsDefined() ? node.Mark().line + 1 : 0; }

// Walks the YAML tree keeping the field path and the line of each node, so
// that every complaint says exactly where it is.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& path, const YAML::Node& at, const std::string& message) const {
    throw ScenarioError(file_, path, LineOf(at), message);
  }

  void ExpectMap(const YAML::Node& n, const std::string& path) const {
    if (!n.IsMap()) Fail(path, n, "must be a mapping of keys to values");
  }

  void AllowOnly(const YAML::Node& n, const std::string& path, std::initializer_list<const char*> keys) const {
    ExpectMap(n, path);
    const std::set<std::string> allowed(keys.begin(), keys.end());
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) Fail(path, kv.first, "keys must be plain names");
      const std::string key = kv.first.Scalar();
      // yaml-cpp keeps the first of two equal keys; a user editing the second would be ignored.
      if (!seen.insert(key).second) Fail(Join(path, key), kv.first, fmt::format("duplicate key '{}'", key));
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
        Fail(Join(path, key), kv.first, fmt::format("unknown key '{}' (expected one of: {})", key, list));
      }
    }
  }

  YAML::Node Require(const YAML::Node& map, const std::string& path, const char* key) const {
    const YAML::Node child = map[key];
    if (!child.IsDefined() || child.IsNull()) Fail(Join(path, key), map, "is required but missing");
    return child;
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string Index(const std::string& path, std::size_t i) { return fmt::format("{}[{}]", path, i); }

  double Number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) Fail(path, n, "must be a number");
    double value = 0.0;
    try {
      value = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(path, n, fmt::format("must be a number, got '{}'", n.Scalar()));
    }
    if (!std::isfinite(value)) Fail(path, n, fmt::format("must be finite, got '{}'", n.Scalar()));
    return value;
  }

  double Positive(const YAML::Node& n, const std::string& path) const {
    const double v = Number(n, path);
    if (v <= 0.0) Fail(path, n, fmt::format("must be > 0, got {}", v));
    return v;
  }

  double NonNegative(const YAML::Node& n, const std::string& path) const {
    const double v = Number(n, path);
    if (v < 0.0) Fail(path, n, fmt::format("must be >= 0, got {}", v));
    return v;
  }

  std::vector<double> Numbers(const YAML::Node& n, const std::string& path, std::size_t expected = 0) const {
    if (!n.IsSequence()) Fail(path, n, "must be a list of numbers");
    if (expected != 0 && n.size() != expected)
      Fail(path, n, fmt::format("must have {} numbers, got {}", expected, n.size()));
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(Number(n[i], Index(path, i)));
    return out;
  }

  Eigen::Vector3d Vector3(const YAML::Node& n, const std::string& path) const {
    const auto v = Numbers(n, path, 3);
    return {v[0], v[1], v[2]};
  }

  Interval Range(const YAML::Node& n, const std::string& path) const {
    const auto v = Numbers(n, path, 2);
    if (!(v[0] < v[1])) Fail(path, n, fmt::format("must be [lo, hi] with lo < hi, got [{}, {}]", v[0], v[1]));
    return {v[0], v[1]};
  }

  VertexList SimplePolygon(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence()) Fail(path, n, "must be a list of [x, y] vertices");
    VertexList v;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const auto xy = Numbers(n[i], Index(path, i), 2);
      v.emplace_back(xy[0], xy[1]);
    }
    std::string why;
    if (!geometry::IsSimplePolygon(v, &why)) Fail(path, n, "is not a simple polygon: " + why);
    return v;
  }

 private:
  std::string file_;
};

geometry::Box ParseWorkspace(const Reader& r, const YAML::Node& n) {
  const std::string path = "workspace";
  if (!n.IsSequence() || n.size() != 2) r.Fail(path, n, "must be [[xmin, ymin], [xmax, ymax]]");
  const auto lo = r.Numbers(n[0], "workspace[0]", 2);
  const auto hi = r.Numbers(n[1], "workspace[1]", 2);
  if (!(lo[0] < hi[0] && lo[1] < hi[1])) r.Fail(path, n, "needs xmin < xmax and ymin < ymax");
  return {Vec2(lo[0], lo[1]), Vec2(hi[0], hi[1])};
}

DynamicObstacle ParseDynamic(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.AllowOnly(n, path, {"name", "radius", "waypoints"});
  DynamicObstacle d;
  const YAML::Node name = n["name"];
  if (name.IsDefined() && !name.IsScalar()) r.Fail(path + ".name", name, "must be text");
  d.name = name.IsDefined() ? name.Scalar() : path;
  d.radius = r.Positive(r.Require(n, path, "radius"), path + ".radius");
  const std::string wp_path = path + ".waypoints";
  const YAML::Node wps = r.Require(n, path, "waypoints");
  if (!wps.IsSequence() || wps.size() == 0) r.Fail(wp_path, wps, "must be a non-empty list of [t, x, y]");
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const auto v = r.Numbers(wps[i], Reader::Index(wp_path, i), 3);
    if (!d.waypoints.empty() && !(v[0] > d.waypoints.back().t))
      r.Fail(Reader::Index(wp_path, i), wps[i],
             fmt::format("waypoint times must increase: {} follows {}", v[0], d.waypoints.back().t));
    d.waypoints.push_back({v[0], Vec2(v[1], v[2])});
  }
  return d;
}

Pose4 ParsePose(const Reader& r, const YAML::Node& n, const std::string& path) {
  const auto v = r.Numbers(n, path, 4);
  return {v[0], v[1], v[2], v[3]};
}

// Fields of the robot type; each block may be partial when `required` is
// false (a robot entry overriding the shared type).
void ApplyBase(const Reader& r, const YAML::Node& n, const std::string& path, bool required, RobotType& t) {
  r.AllowOnly(n, path, {"model", "length", "width"});
  if (const auto m = required ? r.Require(n, path, "model") : n["model"]; m.IsDefined()) {
    const std::string s = m.IsScalar() ? m.Scalar() : "";
    if (s == "differential_drive") t.base_model = BaseModel::kDifferentialDrive;
    else if (s == "holonomic") t.base_model = BaseModel::kHolonomic;
    else r.Fail(path + ".model", m, fmt::format("unknown base model '{}' (expected differential_drive or holonomic)", s));
  }
  if (const auto x = required ? r.Require(n, path, "length") : n["length"]; x.IsDefined())
    t.base_length = r.Positive(x, path + ".length");
  if (const auto x = required ? r.Require(n, path, "width") : n["width"]; x.IsDefined())
    t.base_width = r.Positive(x, path + ".width");
}

void ApplyArm(const Reader& r, const YAML::Node& n, const std::string& path, bool required, RobotType& t) {
  r.AllowOnly(n, path, {"mount", "dh", "tool", "joint_limits"});
  if (const auto x = required ? r.Require(n, path, "mount") : n["mount"]; x.IsDefined())
    t.arm_mount = r.Vector3(x, path + ".mount");
  if (const auto x = required ? r.Require(n, path, "dh") : n["dh"]; x.IsDefined()) {
    if (!x.IsSequence() || x.size() == 0) r.Fail(path + ".dh", x, "must be a non-empty list of [d, a, alpha, theta_offset]");
    if (x.size() > static_cast<std::size_t>(kMaxJoints))
      r.Fail(path + ".dh", x, fmt::format("has {} joints; at most {} are supported", x.size(), kMaxJoints));
    t.dh.clear();
    for (std::size_t i = 0; i < x.size(); ++i) {
      const auto v = r.Numbers(x[i], Reader::Index(path + ".dh", i), 4);
      t.dh.push_back({v[0], v[1], v[2], v[3]});
    }
  }
  if (const auto x = n["tool"]; x.IsDefined()) t.tool = r.Vector3(x, path + ".tool");
  if (const auto x = required ? r.Require(n, path, "joint_limits") : n["joint_limits"]; x.IsDefined()) {
    if (!x.IsSequence()) r.Fail(path + ".joint_limits", x, "must be a list of [lo, hi], one per joint");
    t.joint_limits.clear();
    for (std::size_t i = 0; i < x.size(); ++i) t.joint_limits.push_back(r.Range(x[i], Reader::Index(path + ".joint_limits", i)));
  }
}

void ApplyLimits(const Reader& r, const YAML::Node& n, const std::string& path, bool required, RobotType& t) {
  r.AllowOnly(n, path, {"v", "omega", "joint_velocity"});
  if (const auto x = required ? r.Require(n, path, "v") : n["v"]; x.IsDefined()) t.v = r.Range(x, path + ".v");
  if (const auto x = required ? r.Require(n, path, "omega") : n["omega"]; x.IsDefined())
    t.omega = r.Range(x, path + ".omega");
  if (const auto x = required ? r.Require(n, path, "joint_velocity") : n["joint_velocity"]; x.IsDefined())
    t.joint_velocity = r.Range(x, path + ".joint_velocity");
}

void ApplyCollision(const Reader& r, const YAML::Node& n, const std::string& path, bool required, RobotType& t) {
  r.AllowOnly(n, path, {"base_radius", "arm_radius"});
  if (const auto x = required ? r.Require(n, path, "base_radius") : n["base_radius"]; x.IsDefined())
    t.base_radius = r.Positive(x, path + ".base_radius");
  if (const auto x = required ? r.Require(n, path, "arm_radius") : n["arm_radius"]; x.IsDefined())
    t.arm_radius = r.Positive(x, path + ".arm_radius");
}

void ApplyRobotType(const Reader& r, const YAML::Node& n, const std::string& path, bool required, RobotType& t) {
  auto block = [&](const char* key, auto apply) {
    const YAML::Node b = required ? r.Require(n, path, key) : n[key];
    if (b.IsDefined()) apply(r, b, Reader::Join(path, key), required, t);
  };
  block("base", ApplyBase);
  block("arm", ApplyArm);
  block("limits", ApplyLimits);
  block("collision", ApplyCollision);
}

// `at` is the node whose block holds the robot fields (the shared type or a
// robot entry); the complaint names the joint_limits line when it is there.
void CheckRobotType(const Reader& r, const YAML::Node& at, const std::string& path, const RobotType& t) {
  const YAML::Node arm = at["arm"];
  const YAML::Node limits = arm.IsDefined() && arm.IsMap() ? arm["joint_limits"] : YAML::Node();
  if (t.joint_limits.size() != t.dh.size())
    r.Fail(path + ".arm.joint_limits", limits.IsDefined() ? limits : at,
           fmt::format("has {} rows but arm.dh has {} joints", t.joint_limits.size(), t.dh.size()));
}

PlannerSpec ParsePlanner(const Reader& r, const YAML::Node& n, const std::vector<RobotSpec>& robots) {
  const std::string p = "planner";
  r.AllowOnly(n, p, {"v_op", "horizon", "execute", "dt", "d_safe", "d_safe_dyn", "goal_tolerance", "max_time",
                     "weights", "formation_radius", "solver"});
  PlannerSpec s;
  s.v_op = r.Positive(r.Require(n, p, "v_op"), "planner.v_op");
  s.dt = r.Positive(r.Require(n, p, "dt"), "planner.dt");
  s.horizon = r.Positive(r.Require(n, p, "horizon"), "planner.horizon");
  s.execute = r.Positive(r.Require(n, p, "execute"), "planner.execute");
  auto multiple_of_dt = [&](double value, const char* key) {
    const double k = value / s.dt;
    if (std::abs(k - std::round(k)) > 1e-9 * std::max(1.0, k))
      r.Fail(std::string("planner.") + key, n[key], fmt::format("must be a multiple of dt = {} (got {})", s.dt, value));
  };
  multiple_of_dt(s.horizon, "horizon");
  multiple_of_dt(s.execute, "execute");
  // Sizes that would take the planner hours or all memory are input errors, not work.
  if (s.horizon / s.dt > kMaxHorizonSteps + 0.5)
    r.Fail("planner.horizon", n["horizon"],
           fmt::format("T_h / dt = {:.0f} steps; at most {} (raise dt or shorten the horizon)", s.horizon / s.dt, kMaxHorizonSteps));
  if (s.execute > s.horizon + 1e-12)
    r.Fail("planner.execute", n["execute"], fmt::format("must not exceed horizon ({} > {})", s.execute, s.horizon));
  s.d_safe = r.NonNegative(r.Require(n, p, "d_safe"), "planner.d_safe");
  s.d_safe_dyn = r.NonNegative(r.Require(n, p, "d_safe_dyn"), "planner.d_safe_dyn");
  s.goal_tolerance = r.Positive(r.Require(n, p, "goal_tolerance"), "planner.goal_tolerance");
  s.max_time = r.Positive(r.Require(n, p, "max_time"), "planner.max_time");
  if (s.max_time / s.dt > kMaxRunSteps)
    r.Fail("planner.max_time", n["max_time"],
           fmt::format("max_time / dt = {:.3g} steps; at most {:.0e} (raise dt or lower max_time)", s.max_time / s.dt, kMaxRunSteps));
  const YAML::Node w = r.Require(n, p, "weights");
  r.AllowOnly(w, "planner.weights", {"control", "tracking", "terminal"});
  const YAML::Node control = r.Require(w, "planner.weights", "control");
  s.weights.control = r.Numbers(control, "planner.weights.control");
  for (std::size_t i = 0; i < s.weights.control.size(); ++i)
    if (s.weights.control[i] <= 0.0)
      r.Fail(Reader::Index("planner.weights.control", i), control[i], "must be > 0");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::size_t inputs = static_cast<std::size_t>(robots[i].type.num_inputs());
    if (s.weights.control.size() != inputs)
      r.Fail("planner.weights.control", control,
             fmt::format("has {} weights but robots[{}] has {} inputs ({} base + {} joints)", s.weights.control.size(),
                         i, inputs, robots[i].type.num_base_inputs(), robots[i].type.num_joints()));
  }
  const YAML::Node tracking = r.Require(w, "planner.weights", "tracking");
  const auto tr = r.Numbers(tracking, "planner.weights.tracking", 2);
  for (std::size_t i = 0; i < 2; ++i)
    if (tr[i] <= 0.0) r.Fail(Reader::Index("planner.weights.tracking", i), tracking[i], "must be > 0");
  s.weights.tracking = {tr[0], tr[1]};
  s.weights.terminal = r.Positive(r.Require(w, "planner.weights", "terminal"), "planner.weights.terminal");
  if (const auto f = n["formation_radius"]; f.IsDefined())
    s.formation_radius = r.NonNegative(f, "planner.formation_radius");
  if (const auto solver = n["solver"]; solver.IsDefined()) {
    s.solver = solver.IsScalar() ? solver.Scalar() : "";
    if (s.solver != "ipopt" && s.solver != "interior_point")
      r.Fail("planner.solver", solver, fmt::format("unknown solver '{}' (expected ipopt or interior_point)", s.solver));
  }
  return s;
}

geometry::Polygon PlacedFootprint(const VertexList& footprint, const Pose4& pose) {
  const Eigen::Rotation2D<double> rot(pose.yaw);
  VertexList v;
  for (const Vec2& p : footprint) v.push_back(pose.xy() + rot * p);
  return geometry::ToPolygon(v);
}

void CheckPose(const Reader& r, const YAML::Node& at, const std::string& path, const Scenario& s, const Pose4& pose) {
  namespace bg = boost::geometry;
  const geometry::Polygon placed = PlacedFootprint(s.object.footprint, pose);
  if (!bg::within(pose.xy(), s.workspace) || !bg::covered_by(placed, geometry::ToPolygon(s.workspace)))
    r.Fail(path, at, fmt::format("the object at ({}, {}) is not inside the workspace", pose.x, pose.y));
  for (std::size_t i = 0; i < s.static_obstacles.size(); ++i) {
    if (bg::intersects(placed, geometry::ToPolygon(s.static_obstacles[i])))
      r.Fail(path, at, fmt::format("the object at ({}, {}) overlaps static_obstacles[{}]", pose.x, pose.y, i));
  }
}

// `map: {yaml: PATH, unknown: obstacle|free}`, PATH relative to the scenario's folder.
void ParseSourceMap(const Reader& r, const YAML::Node& map, const std::string& file, Scenario& s) {
  r.AllowOnly(map, "map", {"yaml", "unknown"});
  const YAML::Node yaml = r.Require(map, "map", "yaml");
  if (!yaml.IsScalar()) r.Fail("map.yaml", yaml, "must be the path of a map_server YAML file");
  const std::filesystem::path path = yaml.Scalar();
  s.map_yaml = (path.is_absolute() ? path : std::filesystem::path(file).parent_path() / path).string();
  if (const YAML::Node unknown = map["unknown"]; unknown.IsDefined()) {
    const std::string u = unknown.IsScalar() ? unknown.Scalar() : "";
    if (u != "obstacle" && u != "free") r.Fail("map.unknown", unknown, "must be obstacle or free");
    s.map_unknown_free = u == "free";
  }
}

Scenario Parse(const Reader& r, const YAML::Node& root, const std::string& file) {
  r.AllowOnly(root, "", {"name", "workspace", "static_obstacles", "dynamic_obstacles", "object", "robot", "robots",
                         "planner", "map"});
  Scenario s;
  s.source = file;
  if (const auto name = root["name"]; name.IsDefined()) {
    if (!name.IsScalar()) r.Fail("name", name, "must be text");
    s.name = name.Scalar();
  }
  s.workspace = ParseWorkspace(r, r.Require(root, "", "workspace"));

  if (const auto obs = root["static_obstacles"]; obs.IsDefined() && !obs.IsNull()) {
    if (!obs.IsSequence()) r.Fail("static_obstacles", obs, "must be a list of polygons");
    for (std::size_t i = 0; i < obs.size(); ++i)
      s.static_obstacles.push_back(r.SimplePolygon(obs[i], Reader::Index("static_obstacles", i)));
  }
  if (const auto dyn = root["dynamic_obstacles"]; dyn.IsDefined() && !dyn.IsNull()) {
    if (!dyn.IsSequence()) r.Fail("dynamic_obstacles", dyn, "must be a list");
    for (std::size_t i = 0; i < dyn.size(); ++i) {
      const std::string path = Reader::Index("dynamic_obstacles", i);
      DynamicObstacle d = ParseDynamic(r, dyn[i], path);
      // The report and the outputs tell obstacles apart by name.
      for (std::size_t k = 0; k < s.dynamic_obstacles.size(); ++k)
        if (s.dynamic_obstacles[k].name == d.name)
          r.Fail(path + ".name", dyn[i]["name"],
                 fmt::format("'{}' is already the name of dynamic_obstacles[{}]", d.name, k));
      s.dynamic_obstacles.push_back(std::move(d));
    }
  }

  const YAML::Node obj = r.Require(root, "", "object");
  r.AllowOnly(obj, "object", {"footprint", "start", "goal"});
  s.object.footprint = r.SimplePolygon(r.Require(obj, "object", "footprint"), "object.footprint");
  s.object.start = ParsePose(r, r.Require(obj, "object", "start"), "object.start");
  s.object.goal = ParsePose(r, r.Require(obj, "object", "goal"), "object.goal");

  RobotType shared;
  const YAML::Node robot = r.Require(root, "", "robot");
  ApplyRobotType(r, robot, "robot", /*required=*/true, shared);
  CheckRobotType(r, robot, "robot", shared);

  const YAML::Node robots = r.Require(root, "", "robots");
  if (!robots.IsSequence() || robots.size() == 0) r.Fail("robots", robots, "must be a non-empty list of robots");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string path = Reader::Index("robots", i);
    const YAML::Node entry = robots[i];
    r.AllowOnly(entry, path, {"grasp", "base", "arm", "limits", "collision"});
    RobotSpec spec;
    spec.type = shared;
    ApplyRobotType(r, entry, path, /*required=*/false, spec.type);
    CheckRobotType(r, entry, path, spec.type);
    const YAML::Node grasp = r.Require(entry, path, "grasp");
    s.field_lines[path + ".grasp"] = LineOf(grasp);
    r.AllowOnly(grasp, path + ".grasp", {"position", "yaw"});
    spec.grasp_position = r.Vector3(r.Require(grasp, path + ".grasp", "position"), path + ".grasp.position");
    spec.grasp_yaw = r.Number(r.Require(grasp, path + ".grasp", "yaw"), path + ".grasp.yaw");
    s.robots.push_back(spec);
  }
  s.planner = ParsePlanner(r, r.Require(root, "", "planner"), s.robots);

  if (const YAML::Node map = root["map"]; map.IsDefined() && !map.IsNull()) ParseSourceMap(r, map, file, s);
  CheckPose(r, obj["start"], "object.start", s, s.object.start);
  CheckPose(r, obj["goal"], "object.goal", s, s.object.goal);
  return s;
}

}  // namespace

Scenario ParseScenario(const std::string& yaml_text, const std::string& file_name) {
  const Reader reader(file_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(file_name, "", e.mark.line + 1, "malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ScenarioError(file_name, "", LineOf(root), "the document must be a mapping of keys");
  try {
    return Parse(reader, root, file_name);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file_name, "", e.mark.line + 1, e.msg);
  }
}

std::string ReadScenarioText(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ScenarioError(path, "", 0, "is a directory, not a scenario file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, "", 0, "cannot open the file (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError(path, "", 0, "cannot read the file");
  return text.str();
}

Scenario LoadScenario(const std::string& path) { return ParseScenario(ReadScenarioText(path), path); }

}  // namespace coopmmr::scenario
