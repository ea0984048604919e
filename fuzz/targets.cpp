#include "targets.hpp"

#include COOPMMR_FDP_HEADER  // clang's FuzzedDataProvider.h, by full path (cmake/FuzzedDataProvider.cmake)

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/global/planner.hpp"
#include "coopmmr/scenario/load.hpp"
#include "support/plan_checks.hpp"

namespace coopmmr::fuzz {

namespace {

[[noreturn]] void Broken(const std::string& what) {
  std::fprintf(stderr, "guarantee broken: %s\n", what.c_str());
  std::abort();
}

void Require(bool holds, const std::string& what) {
  if (!holds) Broken(what);
}

// The decoded problem, printed beside a broken guarantee so that a crash
// input can be read (and turned into a unit test) without a debugger.
std::string Describe(const global::GlobalProblem& p) {
  std::ostringstream out;
  out.precision(17);
  auto put = [&](const geometry::Vec2& v) { out << "{" << v.x() << ", " << v.y() << "}"; };
  out << "workspace " << p.workspace.max_corner().x() << " x " << p.workspace.max_corner().y()
      << ", r_f " << p.formation_radius << ", v_op " << p.v_op << ", start ";
  put(p.start);
  out << ", goal ";
  put(p.goal);
  out << "\n";
  for (const auto& poly : p.obstacles) {
    out << "obstacle {";
    for (const auto& v : poly) put(v), out << ", ";
    out << "}\n";
  }
  return out.str();
}

}  // namespace

void ScenarioLoader(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  scenario::Scenario s;
  try {
    s = scenario::ParseScenario(text, "fuzz.yaml");
  } catch (const scenario::ScenarioError& e) {
    Require(e.line() >= 0, "a refusal names a line");
    Require(!e.message().empty(), "a refusal says why");
    return;
  }
  // What the planner relies on once a file is accepted.
  Require(!s.robots.empty(), "robots");
  Require(s.planner.dt > 0 && std::isfinite(s.planner.dt), "dt");
  Require(s.planner.horizon >= s.planner.execute, "execute <= horizon");
  Require(s.workspace.min_corner().x() < s.workspace.max_corner().x(), "workspace");
  for (const auto& o : s.static_obstacles) Require(geometry::IsSimplePolygon(o), "obstacles are simple polygons");
  Require(geometry::IsSimplePolygon(s.object.footprint), "footprint");
  for (const auto& r : s.robots) {
    Require(r.type.joint_limits.size() == r.type.dh.size(), "a joint limit per joint");
    Require(s.planner.weights.control.size() == static_cast<std::size_t>(r.type.num_inputs()), "a weight per input");
  }
}

void GeometryPipeline(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  global::GlobalProblem p;
  const double w = in.ConsumeFloatingPointInRange(1.0, 20.0), h = in.ConsumeFloatingPointInRange(1.0, 20.0);
  p.workspace = geometry::Box({0.0, 0.0}, {w, h});
  auto point = [&] {
    return geometry::Vec2(in.ConsumeFloatingPointInRange(-0.1 * w, 1.1 * w), in.ConsumeFloatingPointInRange(-0.1 * h, 1.1 * h));
  };
  const int obstacles = in.ConsumeIntegralInRange(0, 6);
  for (int i = 0; i < obstacles; ++i) {
    geometry::VertexList poly;
    const int n = in.ConsumeIntegralInRange(3, 8);
    for (int k = 0; k < n; ++k) poly.push_back(point());
    if (geometry::IsSimplePolygon(poly)) p.obstacles.push_back(poly);  // the loader refuses the others
  }
  p.formation_radius = in.ConsumeFloatingPointInRange(0.0, 1.5);
  p.v_op = in.ConsumeFloatingPointInRange(0.05, 1.0);
  p.dt = 0.25;
  p.start = point();
  p.goal = point();
  global::GlobalPlannerOptions options;
  options.diagnose_failure = false;  // ~20 extra searches per failure: fewer inputs per second
  const global::GlobalPlan plan = global::PlanGlobal(p, options);
  if (!plan.ok()) {
    Require(!plan.reason.empty(), std::string("a failed plan says why (") + global::ToString(plan.status) + ")");
    return;
  }
  const testing::PlanCheck check = testing::CheckPlan(p, plan);
  if (!check.ok()) Broken(check.Summary() + "\n" + Describe(p));
}

}  // namespace coopmmr::fuzz
