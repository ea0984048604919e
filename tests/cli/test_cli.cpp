// The command line as users and other tools see it: exit codes, files
// written (or not), the contract's plan.json fields.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr
};

Result RunCli(const std::string& args) {
  Result r;
  const std::string cmd = std::string(COOPMMR_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int raw = pipe ? pclose(pipe) : -1;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("coopmmr_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::string Scenario(const std::string& name) { return std::string(COOPMMR_SOURCE_DIR) + "/scenarios/" + name + ".yaml"; }

fs::path WriteTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << text;
  return p;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Cli, PlanWritesTheContractsPlanJsonAndAPicture) {
  const fs::path out = FreshDir("plan");
  const Result r = RunCli("plan " + Scenario("paper_sim") + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(fs::exists(out / "plan.json"));
  ASSERT_TRUE(fs::exists(out / "plan.svg"));
  const auto j = nlohmann::json::parse(ReadAll(out / "plan.json"));
  EXPECT_GT(j.at("dilation_radius").get<double>(), 0.3);
  EXPECT_GE(j.at("path").size(), 2u);
  ASSERT_EQ(j.at("regions").size(), j.at("path").size() - 1);
  for (const auto& region : j.at("regions")) {
    EXPECT_EQ(region.at("A").size(), region.at("b").size());
    EXPECT_EQ(region.at("A").size(), region.at("vertices").size());
    EXPECT_TRUE(region.contains("segment"));
  }
  EXPECT_GE(j.at("reference").at("control_points").size(), 2u);
  for (const char* k : {"path", "regions", "reference"}) EXPECT_GE(j.at("timing_s").at(k).get<double>(), 0.0);
  const std::string svg = ReadAll(out / "plan.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("convex region"), std::string::npos);  // the legend
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "temporary file left behind";
  fs::remove_all(out);
}

TEST(Cli, BuiltInScenarioByName) {
  const fs::path out = FreshDir("builtin");
  EXPECT_EQ(RunCli("plan compare --out " + out.string() + " -q").status, 0);
  EXPECT_TRUE(fs::exists(out / "plan.json"));
  const Result list = RunCli("scenarios");
  EXPECT_EQ(list.status, 0);
  EXPECT_NE(list.output.find("paper_sim"), std::string::npos);
  fs::remove_all(out);
}

TEST(Cli, InvalidScenarioExitsTwoNamingFileFieldAndLineAndWritesNothing) {
  std::string text = ReadAll(Scenario("paper_sim"));
  text.replace(text.find("v_op: 0.15"), 10, "v_op: fast");
  const fs::path bad = WriteTemp("bad_vop", text);
  const fs::path out = FreshDir("invalid");
  const Result r = RunCli("plan " + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(bad.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("planner.v_op"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(bad.string() + ":66:"), std::string::npos) << r.output;  // file:line of v_op
  EXPECT_FALSE(fs::exists(out)) << "an invalid input must write nothing";
  fs::remove(bad);
}

TEST(Cli, MissingFileAndBadArgumentsExitTwo) {
  const fs::path out = FreshDir("missing");
  EXPECT_EQ(RunCli("plan /no/such/file.yaml --out " + out.string()).status, 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(RunCli("plan").status, 2);
  EXPECT_EQ(RunCli("frobnicate").status, 2);
  EXPECT_EQ(RunCli("--help").status, 0);
  const Result help = RunCli("plan --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("Example"), std::string::npos);
}

TEST(Cli, UnreachableGraspIsInvalidInput) {
  std::string text = ReadAll(Scenario("compare"));
  text.replace(text.find("position: [-0.35, 0.0, 0.0]"), 27, "position: [-0.35, 0.0, 1.5]");
  const fs::path bad = WriteTemp("unreachable", text);
  const Result r = RunCli("plan " + bad.string() + " --out " + FreshDir("unreach").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("robots[1].grasp"), std::string::npos) << r.output;
  fs::remove(bad);
}

TEST(Cli, NoPathExitsOneAndStillWritesThePlanWithTheReason) {
  std::string text = ReadAll(Scenario("compare"));
  // Close the room: a wall from the floor to the ceiling at x in [3.0, 3.6].
  text.replace(text.find("[[3.0, 0.0], [3.6, 0.0], [3.6, 1.6], [3.0, 1.6]]"), 48,
               "[[3.0, 0.0], [3.6, 0.0], [3.6, 5.0], [3.0, 5.0]]");
  const fs::path bad = WriteTemp("walled", text);
  const fs::path out = FreshDir("nopath");
  const Result r = RunCli("plan " + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 1) << r.output;
  ASSERT_TRUE(fs::exists(out / "plan.json"));
  const auto j = nlohmann::json::parse(ReadAll(out / "plan.json"));
  EXPECT_EQ(j.at("status"), "no_path");
  EXPECT_NE(j.at("reason").get<std::string>().find("walled off"), std::string::npos);
  fs::remove(bad);
  fs::remove_all(out);
}

}  // namespace
