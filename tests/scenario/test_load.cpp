#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "coopmmr/scenario/load.hpp"
#include "support/source_path.hpp"

namespace coopmmr::scenario {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string PaperSim() { return ReadFile(coopmmr::testing::ScenarioPath("paper_sim")); }

// Replaces the first match of `pattern` in the paper_sim text.
std::string Mutated(const std::string& pattern, const std::string& replacement) {
  const std::string text = PaperSim();
  const std::string out = std::regex_replace(text, std::regex(pattern), replacement, std::regex_constants::format_first_only);
  EXPECT_NE(out, text) << "pattern not found: " << pattern;
  return out;
}

struct BadCase {
  const char* name;
  const char* pattern;
  const char* replacement;
  const char* field;    // expected field path
  const char* message;  // expected part of the message
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, IsRefusedNamingFieldAndLine) {
  const BadCase& c = GetParam();
  const std::string text = Mutated(c.pattern, c.replacement);
  try {
    ParseScenario(text, "bad.yaml");
    FAIL() << "accepted: " << c.name;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_NE(e.message().find(c.message), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
    // The line named is the line of the offending text (or its parent's).
    std::istringstream lines(text);
    std::string line;
    for (int i = 0; i < e.line(); ++i) std::getline(lines, line);
    const std::string leaf = std::regex_replace(std::string(c.field), std::regex(R"(^.*\.|\[\d+\]$)"), "");
    const std::string key = std::regex_replace(leaf, std::regex(R"(\[\d+\])"), "");
    if (e.message().find("required") != std::string::npos) return;  // a missing key: its block's line
    EXPECT_TRUE(line.find(key) != std::string::npos || line.find('[') != std::string::npos ||
                line.find('-') != std::string::npos)
        << "line " << e.line() << " is '" << line << "' for " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScenario,
    ::testing::Values(
        BadCase{"wrong type", R"(v_op: 0\.15)", "v_op: fast", "planner.v_op", "must be a number"},
        BadCase{"nan", R"(v_op: 0\.15)", "v_op: .nan", "planner.v_op", "finite"},
        BadCase{"infinite", R"(d_safe: 0\.05)", "d_safe: .inf", "planner.d_safe", "finite"},
        BadCase{"zero dt", R"(dt: 0\.25)", "dt: 0", "planner.dt", "> 0"},
        BadCase{"horizon not multiple", R"(horizon: 9\.0)", "horizon: 9.1", "planner.horizon", "multiple of dt"},
        BadCase{"execute > horizon", R"(execute: 3\.0)", "execute: 12.0", "planner.execute", "must not exceed"},
        BadCase{"unknown key", R"(v_op: 0\.15)", "v_op: 0.15\n  speed: 3", "planner.speed", "unknown key"},
        BadCase{"missing key", R"(  goal_tolerance: 0\.05[^\n]*\n)", "", "planner.goal_tolerance", "required"},
        BadCase{"unknown base model", "model: differential_drive", "model: tracked", "robot.base.model",
                "unknown base model"},
        BadCase{"negative size", R"(length: 0\.28)", "length: -0.28", "robot.base.length", "> 0"},
        BadCase{"zero radius", R"(base_radius: 0\.18)", "base_radius: 0", "robot.collision.base_radius", "> 0"},
        BadCase{"limits lo >= hi", R"(omega: \[-0\.8, 0\.8\])", "omega: [0.8, -0.8]", "robot.limits.omega", "lo < hi"},
        BadCase{"joint limit rows", R"(joint_limits: \[\[-2\.6, 2\.6\], )", "joint_limits: [", "robot.arm.joint_limits",
                "rows but arm.dh has"},
        BadCase{"weights length", R"(control: \[0\.05, )", "control: [", "planner.weights.control", "inputs"},
        BadCase{"weight non-positive", R"(terminal: 1\.0e5)", "terminal: 0", "planner.weights.terminal", "> 0"},
        BadCase{"two vertices", R"(- \[\[7\.9, 7\.7\], \[8\.9, 7\.7\], \[8\.9, 8\.7\], \[7\.9, 8\.7\]\])",
                "- [[7.9, 7.7], [8.9, 7.7]]", "static_obstacles[7]", "at least 3"},
        BadCase{"self-intersecting", R"(- \[\[7\.9, 7\.7\], \[8\.9, 7\.7\], \[8\.9, 8\.7\], \[7\.9, 8\.7\]\])",
                "- [[7.9, 7.7], [8.9, 8.7], [8.9, 7.7], [7.9, 8.7]]", "static_obstacles[7]", "intersect"},
        BadCase{"waypoints not increasing", R"(\[20\.0, 9\.6, 2\.6\])", "[0.0, 9.6, 2.6]",
                "dynamic_obstacles[0].waypoints[1]", "must increase"},
        BadCase{"start outside", R"(start: \[1\.2, 1\.35)", "start: [11.2, 1.35", "object.start", "not inside the workspace"},
        BadCase{"goal in obstacle", R"(goal:  \[2\.2, 8\.4)", "goal:  [8.4, 8.2", "object.goal", "overlaps static_obstacles[7]"},
        BadCase{"no robots", R"(robots:[\s\S]*?(?=\nplanner:))", "robots: []\n", "robots", "non-empty"},
        BadCase{"grasp not 3 numbers", R"(position: \[0\.25, 0\.0, 0\.0\])", "position: [0.25, 0.0]",
                "robots[0].grasp.position", "3 numbers"},
        BadCase{"duplicate key", R"(v_op: 0\.15)", "v_op: 0.15\n  v_op: 0.2", "planner.v_op", "duplicate key"},
        BadCase{"name not text", R"(name: paper_sim)", "name: [a, b]", "name", "must be text"},
        BadCase{"too many horizon steps", R"(dt: 0\.25)", "dt: 0.0001", "planner.horizon", "at most 1000"},
        BadCase{"too many run steps", R"(max_time: [0-9.]+)", "max_time: 1.0e7", "planner.max_time", "at most"},
        BadCase{"unknown solver", R"(  weights:)", "  solver: magic\n  weights:", "planner.solver",
                "unknown solver"},
        BadCase{"dynamic obstacle name taken", R"(name: upper_room)", "name: crossing", "dynamic_obstacles[1].name",
                "already the name of dynamic_obstacles[0]"},
        BadCase{"dynamic obstacle name not text", R"(name: upper_room)", "name: {a: 1}",
                "dynamic_obstacles[1].name", "must be text"}),
    [](const ::testing::TestParamInfo<BadCase>& param) {
      return std::regex_replace(param.param.name, std::regex("[^A-Za-z0-9]"), "_");
    });

TEST(LoadScenario, PaperScenariosLoad) {
  for (const char* name : {"paper_sim", "paper_hw", "compare"}) {
    const Scenario s = LoadScenario(coopmmr::testing::ScenarioPath(name));
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.robots.empty());
  }
  const Scenario sim = LoadScenario(coopmmr::testing::ScenarioPath("paper_sim"));
  EXPECT_EQ(sim.robots.size(), 5u);
  EXPECT_EQ(sim.static_obstacles.size(), 8u);
  EXPECT_EQ(sim.robots[0].type.num_joints(), 5);
  EXPECT_EQ(sim.robots[0].type.num_inputs(), 7);
  EXPECT_DOUBLE_EQ(sim.planner.horizon, 9.0);
  EXPECT_GT(sim.LineOf("robots[2].grasp"), 0);
  const Scenario hw = LoadScenario(coopmmr::testing::ScenarioPath("paper_hw"));
  EXPECT_DOUBLE_EQ(hw.robots[0].type.tool.z(), 0.12);
}

TEST(LoadScenario, RobotEntryOverridesTheSharedType) {
  const std::string text = Mutated(R"(- grasp: \{position: \[0\.25, 0\.0, 0\.0\], yaw: 3\.141592653589793\})",
                                   "- grasp: {position: [0.25, 0.0, 0.0], yaw: 3.141592653589793}\n"
                                   "    base: {model: holonomic}\n    limits: {v: [-0.2, 0.2]}");
  try {
    ParseScenario(text, "x.yaml");
    FAIL() << "weights should no longer fit the holonomic robot";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "planner.weights.control");
    EXPECT_NE(e.message().find("robots[0] has 8 inputs"), std::string::npos) << e.what();
  }
}

TEST(LoadScenario, MalformedYamlAndMissingFile) {
  try {
    ParseScenario("workspace: [[0, 0], [1, 1]\nname: x\n", "broken.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(e.message().find("malformed YAML"), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0);
  }
  EXPECT_THROW(LoadScenario("/nonexistent/file.yaml"), ScenarioError);
  try {
    LoadScenario("/nonexistent/file.yaml");
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/file.yaml"), std::string::npos);
  }
  try {
    LoadScenario(COOPMMR_SOURCE_DIR);
    FAIL() << "a directory was read as a scenario";
  } catch (const ScenarioError& e) {
    EXPECT_NE(e.message().find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(DynamicObstacle, HoldsBeforeAndAfterAndInterpolates) {
  DynamicObstacle d;
  d.waypoints = {{10, {0, 0}}, {20, {10, 0}}};
  EXPECT_TRUE(d.PositionAt(0).isApprox(Vec2(0, 0)));
  EXPECT_TRUE(d.PositionAt(15).isApprox(Vec2(5, 0)));
  EXPECT_TRUE(d.PositionAt(30).isApprox(Vec2(10, 0)));
  EXPECT_TRUE(d.VelocityAt(15).isApprox(Vec2(1, 0)));
  EXPECT_TRUE(d.VelocityAt(5).isZero());
  EXPECT_TRUE(d.VelocityAt(25).isZero());
}

}  // namespace
}  // namespace coopmmr::scenario
