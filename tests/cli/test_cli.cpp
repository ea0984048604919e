// The command line as users and other tools see it: exit codes, files
// written (or not), the contract's plan.json fields.

#include <gtest/gtest.h>

#include "support/process.hpp"
#include "support/scratch.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include "support/source_path.hpp"

namespace {

namespace fs = std::filesystem;

using Result = coopmmr::testing::ProcessResult;

Result RunCli(const std::string& args) {
  std::string command(COOPMMR_CLI);
  command.append(" ").append(args).append(" 2>&1");  // appended: see support/source_path.hpp
  return coopmmr::testing::RunShell(command);
}

fs::path FreshDir(const std::string& name) {
  const fs::path d = coopmmr::testing::ScratchPath("cli_" + name);
  fs::remove_all(d);
  return d;
}

std::string Scenario(const std::string& name) { return coopmmr::testing::ScenarioPath(name); }

fs::path WriteTemp(const std::string& name, const std::string& text) {
  const fs::path p = coopmmr::testing::ScratchPath(name + ".yaml");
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

TEST(Cli, NarrowGapExitsOneNamingTheWidestFormationThatWouldPass) {
  std::string text = ReadAll(Scenario("compare"));
  // A doorway 0.6 m wide: far narrower than the formation (r_f ~ 0.7 m).
  text.replace(text.find("[[3.0, 0.0], [3.6, 0.0], [3.6, 1.6], [3.0, 1.6]]"), 48,
               "[[3.0, 0.0], [3.6, 0.0], [3.6, 2.2], [3.0, 2.2]]\n  - [[3.0, 2.8], [3.6, 2.8], [3.6, 5.0], [3.0, 5.0]]");
  const fs::path bad = WriteTemp("narrow", text);
  const fs::path out = FreshDir("narrow");
  const Result r = RunCli("plan " + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("no plan"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "plan.json"));
  fs::remove(bad);
  fs::remove_all(out);
}

TEST(Cli, AReferenceTooFineToSampleIsInvalidInputAndWritesNothing) {
  std::string text = ReadAll(Scenario("compare"));
  text.replace(text.find("v_op: 0.15"), 10, "v_op: 1e-9");
  const fs::path bad = WriteTemp("crawl", text);
  const fs::path out = FreshDir("crawl");
  const Result r = RunCli("run " + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("planner.v_op"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove(bad);
}

std::string Fixture(const std::string& name) { return coopmmr::testing::SourcePath({"tests/data/", name, ".yaml"}); }

TEST(Cli, ReproducibleRunsAreByteIdentical) {
  std::string files[2][2];
  for (int i = 0; i < 2; ++i) {
    const fs::path out = FreshDir("repro" + std::to_string(i));
    const Result r = RunCli("run " + Fixture("short_hop") + " --out " + out.string() + " --reproducible -q");
    ASSERT_EQ(r.status, 0) << r.output;
    files[i][0] = ReadAll(out / "plan.json");
    files[i][1] = ReadAll(out / "trajectory.csv");
    fs::remove_all(out);
  }
  EXPECT_FALSE(files[0][1].empty());
  EXPECT_EQ(files[0][0], files[1][0]) << "plan.json differs";
  EXPECT_EQ(files[0][1], files[1][1]) << "trajectory.csv differs";
  EXPECT_EQ(nlohmann::json::parse(files[0][0]).at("timing_s").at("path").get<double>(), 0.0);
}

TEST(Cli, PlansDifferOnlyInTheirMeasuredTimes) {
  nlohmann::json plans[2];
  std::string reproducible[2];
  for (int i = 0; i < 2; ++i) {
    const fs::path out = FreshDir("plandet" + std::to_string(i));
    ASSERT_EQ(RunCli("plan " + Scenario("concave_clutter") + " --out " + out.string() + " -q").status, 0);
    plans[i] = nlohmann::json::parse(ReadAll(out / "plan.json"));
    EXPECT_GT(plans[i].at("timing_s").at("total").get<double>(), 0.0);  // measured by default
    plans[i].erase("timing_s");
    ASSERT_EQ(RunCli("plan " + Scenario("concave_clutter") + " --out " + out.string() + " -q --reproducible").status, 0);
    reproducible[i] = ReadAll(out / "plan.json");
    fs::remove_all(out);
  }
  EXPECT_EQ(plans[0], plans[1]);
  EXPECT_EQ(reproducible[0], reproducible[1]);
}

TEST(Cli, RunWritesTheContractsFilesAndVerifyAgrees) {
  const fs::path out = FreshDir("run");
  // Lifted time cap: the outcome must not depend on the machine's speed.
  const Result r = RunCli("run " + Fixture("short_hop") + " --solve-time-cap 1000 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("horizon"), std::string::npos) << "progress on stderr";
  for (const char* f : {"plan.json", "plan.svg", "trajectory.csv", "summary.json"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto j = nlohmann::json::parse(ReadAll(out / "summary.json"));
  EXPECT_EQ(j["status"], "reached");
  for (const char* k : {"time_to_goal", "path_length", "min_static_margin", "min_dynamic_margin", "max_grasp_error"})
    EXPECT_TRUE(j[k].is_number()) << k;
  EXPECT_GT(j["min_static_margin"].get<double>(), 0.0);
  EXPECT_LT(j["max_grasp_error"].get<double>(), 1e-3);
  for (const char* k : {"min", "mean", "sd", "max"}) EXPECT_TRUE(j["solve_time_s"][k].is_number()) << k;
  for (const char* k : {"sum_norm", "mean_norm", "sd_norm"}) EXPECT_TRUE(j["control_effort"][k].is_number()) << k;
  ASSERT_FALSE(j["horizons"].empty());
  for (const auto& h : j["horizons"]) {
    EXPECT_TRUE(h["t0"].is_number());
    EXPECT_TRUE(h["iterations"].is_number_integer());
    const std::string st = h["status"];
    EXPECT_TRUE(st == "solved" || st == "feasible" || st == "failed") << st;
  }
  const std::string header = ReadAll(out / "trajectory.csv").substr(0, 60);
  EXPECT_EQ(header.rfind("t,obj_x,obj_y,obj_z,obj_yaw,r1_x,r1_y,r1_phi,r1_q1", 0), 0u) << header;

  const Result v = RunCli("verify " + Fixture("short_hop") + " " + out.string());
  EXPECT_EQ(v.status, 0) << v.output;
  EXPECT_NE(v.output.find("all checks hold"), std::string::npos) << v.output;
  fs::remove_all(out);
}

// --standing-safe reaches the controller: with a walker crossing the route
// the run still arrives and verifies; a non-positive value is invalid input.
TEST(Cli, StandingSafetyIsAnOptionOfRunThatStillArrives) {
  const fs::path out = FreshDir("standing_safe");
  const Result r = RunCli("run " + Fixture("short_hop") + " -q --standing-safe 5 --solve-time-cap 1000 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(RunCli("verify " + Fixture("short_hop") + " " + out.string() + " -q").status, 0);
  fs::remove_all(out);
  const Result bad = RunCli("run " + Fixture("short_hop") + " --standing-safe 0 --out " + out.string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("standing-safe"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(out / "plan.json"));
  EXPECT_NE(RunCli("run --help").output.find("--standing-safe"), std::string::npos);
}

// On depot (2152 obstacle vertices, so the planner does start its second
// thread) one thread and the default give the same plan.json, byte for
// byte; 0 threads is invalid input.
TEST(Cli, PlanThreadsChangeNothingButTheTime) {
  const fs::path one = FreshDir("threads_one"), two = FreshDir("threads_two");
  ASSERT_EQ(RunCli("plan depot -q --reproducible --threads 1 --out " + one.string()).status, 0);
  ASSERT_EQ(RunCli("plan depot -q --reproducible --out " + two.string()).status, 0);
  EXPECT_EQ(ReadAll(one / "plan.json"), ReadAll(two / "plan.json"));
  fs::remove_all(one);
  const Result bad = RunCli("plan depot --threads 0 --out " + one.string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("threads"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(one / "plan.json"));
  EXPECT_NE(RunCli("run --help").output.find("--threads"), std::string::npos);
}

TEST(Cli, VerifyExitsOneOnATamperedRunAndTwoOnAMissingOne) {
  const fs::path out = FreshDir("tamper");
  ASSERT_EQ(RunCli("run " + Fixture("short_hop") + " -q --solve-time-cap 1000 --out " + out.string()).status, 0);
  std::string csv = ReadAll(out / "trajectory.csv");
  // Teleport robot 1 at row 3: its x column is the sixth.
  std::vector<std::string> lines;
  std::istringstream in(csv);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_GT(lines.size(), 4u);
  std::string& row = lines[3];
  std::size_t pos = 0;
  for (int c = 0; c < 5; ++c) pos = row.find(',', pos) + 1;
  row.replace(pos, row.find(',', pos) - pos, "0.5");
  std::ofstream o(out / "trajectory.csv");
  for (const auto& l : lines) o << l << "\n";
  o.close();
  const Result v = RunCli("verify " + Fixture("short_hop") + " " + out.string());
  EXPECT_EQ(v.status, 1) << v.output;
  EXPECT_NE(v.output.find("FAIL"), std::string::npos) << v.output;
  EXPECT_EQ(RunCli("verify " + Fixture("short_hop") + " " + (out / "nowhere").string()).status, 2);
  fs::remove_all(out);
}

TEST(Cli, RunThatDoesNotArriveExitsOneWithTheReasonInTheSummary) {
  const fs::path out = FreshDir("late");
  std::string yaml = ReadAll(Fixture("short_hop"));
  yaml.replace(yaml.find("max_time: 40.0"), 14, "max_time: 2.0");
  const fs::path file = WriteTemp("late", yaml);
  const Result r = RunCli("run " + file.string() + " --solve-time-cap 1000 --out " + out.string());
  EXPECT_EQ(r.status, 1) << r.output;
  const auto j = nlohmann::json::parse(ReadAll(out / "summary.json"));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["reason"].get<std::string>().find("max_time"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
  fs::remove(file);
  fs::remove_all(out);
}

TEST(Cli, RunHelpTeachesTheDefault) {
  const Result r = RunCli("run --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("paper_sim"), std::string::npos) << r.output;
}

std::string MapYaml(const std::string& name) { return coopmmr::testing::SourcePath({"scenarios/maps/", name, ".yaml"}); }

TEST(Cli, ImportMapWritesAScenarioThatPlansAndTheReportDrawsTheCells) {
  const fs::path d = FreshDir("import_map");
  const fs::path out = d / "depot_compare.yaml";
  const Result r = RunCli("import-map " + MapYaml("depot") + " --template compare --start 3,4 --goal 12,4.2 --out " +
                          out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("polygons"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(out));
  const std::string text = ReadAll(out);
  EXPECT_NE(text.find("map:"), std::string::npos);
  const Result plan = RunCli("plan " + out.string() + " --out " + (d / "plan").string());
  EXPECT_EQ(plan.status, 0) << plan.output;
  // The map's cells are drawn under the polygons: the picture is embedded.
  EXPECT_NE(ReadAll(d / "plan" / "plan.svg").find("data:image/png;base64,"), std::string::npos);
}

TEST(Cli, ImportMapBadInputExitsTwoAndWritesNothing) {
  const fs::path d = FreshDir("import_map_bad");
  fs::create_directories(d);
  const fs::path out = d / "s.yaml";
  std::ofstream(d / "nomap.yaml") << "image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.25\n";
  Result r = RunCli("import-map " + (d / "nomap.yaml").string() + " --template compare --start 3,4 --goal 12,4 --out " +
                    out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("image"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // The start on the pillar at (7.6, 4.0).
  r = RunCli("import-map " + MapYaml("depot") + " --template compare --start 7.6,4.0 --goal 12,4 --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("start"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = RunCli("import-map " + MapYaml("depot") + " --template compare --start 3,4 --goal 12,40 --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("outside the map"), std::string::npos) << r.output;
  r = RunCli("import-map " + MapYaml("depot") + " --template compare --start 3 --goal 12,4 --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, ImportedStartAndGoalThatAreNotConnectedPlanToExitOne) {
  // With unknown space free, a goal outside the TurtleBot3 arena's wall is
  // a valid scenario that no path reaches.
  const fs::path d = FreshDir("import_map_apart");
  const fs::path out = d / "apart.yaml";
  const Result r = RunCli("import-map " + MapYaml("tb3_sandbox") +
                          " --template compare --unknown free --start -1.1,-0.5 --goal -7,-7 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const Result plan = RunCli("plan " + out.string() + " --out " + (d / "plan").string());
  EXPECT_EQ(plan.status, 1) << plan.output;
  EXPECT_NE(ReadAll(d / "plan" / "plan.json").find("\"path\""), std::string::npos);
}

TEST(Cli, ImportMapHelpTeachesTheFlags) {
  const Result r = RunCli("import-map --help");
  EXPECT_EQ(r.status, 0);
  for (const char* flag : {"--template", "--start", "--goal", "--out", "--unknown", "--tolerance", "map_server"})
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag;
}

}  // namespace
