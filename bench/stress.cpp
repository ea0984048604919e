// The randomized stress batch (larger than CI's): seeded scenarios through
// the offline plan and through the whole run + verifier, with the success
// rate and every failure mode counted (tests/support/stress.hpp).
//   ./build/bench/stress [PLANS] [RUNS] [ROOM_SIDE_M]        (--help for the whole usage)
//   ./build/bench/stress --yaml SEED [ROOM_SIDE_M]   prints one run case's scenario
//   --map MAP_YAML (with --yaml or campaign): scenarios on a ROS map instead
//       (RandomMapScenarioYaml), e.g. scenarios/maps/depot.yaml;
//       --min-trip M: the least start-goal distance (default 4 m)
//   ./build/bench/stress campaign [RUNS] [FIRST_SEED] [ROOM_SIDE_M] [spread=S] [escape=0|1] [standing_safe=SECONDS] [backup_ahead=0|1] [retreat=0|1] [elastic=0|1] [resume=0|1] [terminal_clear=SECONDS] [stops=0|1] [--keep DIR] [--map MAP_YAML]
//       the closed-loop campaign (issue 14): default 200 runs from seed
//       200001, each run alone on the machine with the scenario's real-time
//       solve caps, reported by verdict, team size, base model and movers,
//       with every miss's seed and cause; --keep DIR writes every miss's
//       scenario and trajectory for `coopmmr verify` / `coopmmr plot`
// defaults 2000 plans, 100 runs in 5.5 m rooms with 2-4 obstacles (0: rooms
// scaled with 3-10 obstacles, as the plan batch).

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <memory>

#include "coopmmr/scenario/load.hpp"
#include "coopmmr/scenario/random_map_scenario.hpp"
#include "coopmmr/solver/retained_memory.hpp"
#include "coopmmr/sim/pipeline.hpp"
#include "support/route_timing.hpp"
#include "support/stress.hpp"

namespace {

// The options of the run batch: small rooms with 2-4 obstacles, or (room 0)
// the plan batch's rooms.
coopmmr::scenario::RandomScenarioOptions RunOptions(double room) {
  coopmmr::scenario::RandomScenarioOptions o;
  o.workspace_size = room;
  if (room > 0) {
    o.min_obstacles = 2;
    o.max_obstacles = 4;
  }
  return o;
}

using Options = coopmmr::nmpc::ControllerOptions;

// The campaign's key=value controller settings.
struct Setting {
  const char* key;
  const char* value;  ///< what the value is, for the help
  void (*set)(Options&, double);
};
constexpr Setting kSettings[] = {
    {"spread", "S", [](Options& o, double v) { o.prediction_spread = v; }},
    {"escape", "0|1", [](Options& o, double v) { o.escape_when_standing_is_struck = v != 0; }},
    {"standing_safe", "SECONDS", [](Options& o, double v) { o.standing_safe_seconds = v; }},
    {"backup_ahead", "0|1", [](Options& o, double v) { o.backup_checks_planned_steps = v != 0; }},
    {"retreat", "0|1", [](Options& o, double v) { o.retreat_when_standing_is_struck = v != 0; }},
    {"elastic", "0|1", [](Options& o, double v) { o.elastic_when_start_breaks_rows = v != 0; }},
    {"resume", "0|1", [](Options& o, double v) { o.resume_unfinished_solves = v != 0; }},
    {"terminal_clear", "SECONDS", [](Options& o, double v) { o.terminal_clear_seconds = v; }},
    {"stops", "0|1", [](Options& o, double v) { o.escape_backup_keeps_clear_of_stops = v != 0; }},
    {"escape_stops", "0|1", [](Options& o, double v) { o.escape_keeps_clear_of_stops = v != 0; }},
    {"pace", "N", [](Options& o, double v) { o.lane_crossing_pace = static_cast<int>(v); }},
    {"gate", "0|1", [](Options& o, double v) { o.lane_gate = v != 0; }},
    {"prepared_mu", "MU", [](Options& o, double v) { o.prepared_guess_barrier = v; }},
    {"patrols", "0|1", [](Options& o, double v) { o.learn_patrols = v != 0; }},
    {"prepare", "0|1", [](Options& o, double v) { o.prepare_next_plan = v != 0; }},
    {"first_gn", "N", [](Options& o, double v) { o.first_plan_gauss_newton_iterations = static_cast<int>(v); }},
};

// "spread=S, escape=0|1, ...": every setting, for the help and the error.
std::string SettingsList() {
  std::string list;
  for (const Setting& k : kSettings) list += std::string(list.empty() ? "" : ", ") + k.key + "=" + k.value;
  return list;
}

using Adjust = std::function<void(Options&)>;

// The settings given, read once before any run: an unknown key or a value
// that is not wholly a number stops the bench.
Adjust ParseSettings(const std::vector<std::string>& settings) {
  std::vector<std::pair<void (*)(Options&, double), double>> given;
  for (const std::string& s : settings) {
    const std::size_t eq = s.find('=');
    const Setting* found = nullptr;
    for (const Setting& k : kSettings)
      if (eq != std::string::npos && s.compare(0, eq, k.key) == 0 && eq == std::strlen(k.key)) found = &k;
    char* end = nullptr;
    const double value = found ? std::strtod(s.c_str() + eq + 1, &end) : 0.0;
    if (!found || end == s.c_str() + eq + 1 || *end != '\0') {
      std::fprintf(stderr, "bad setting %s (%s)\n", s.c_str(), SettingsList().c_str());
      std::exit(2);
    }
    given.emplace_back(found->set, value);
  }
  return [given](Options& o) {
    for (const auto& [set, value] : given) set(o, value);
  };
}

// The campaign's scenarios: random rooms, or random trips on a map (read
// once; an unreadable map stops the bench with the loader's message).
coopmmr::testing::ScenarioSource Source(const std::string& map_yaml, double room, double min_trip) {
  using namespace coopmmr;
  if (map_yaml.empty()) {
    const scenario::RandomScenarioOptions o = RunOptions(room);
    return [o](std::uint64_t seed) { return scenario::RandomScenarioYaml(seed, o); };
  }
  try {
    auto map = std::make_shared<const scenario::OccupancyMap>(scenario::LoadOccupancyMap(map_yaml));
    scenario::RandomMapScenarioOptions o;
    o.min_trip = min_trip;
    o.max_trip = std::max(o.max_trip, min_trip);
    return [map, o](std::uint64_t seed) { return scenario::RandomMapScenarioYaml(seed, *map, o); };
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    std::exit(2);
  }
}

// The seed directories of campaign --keep DIRs, in order.
std::vector<std::filesystem::path> KeptSeeds(const std::vector<std::string>& dirs, const char* holding) {
  std::vector<std::filesystem::path> seeds;
  for (const std::string& dir : dirs)
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (std::filesystem::exists(e.path() / holding)) seeds.push_back(e.path());
  std::sort(seeds.begin(), seeds.end());
  return seeds;
}

// `stress after-end`: one line per kept miss that has a trajectory, its
// last row short of the goal.
int AfterEnd(const std::vector<std::string>& dirs) {
  using namespace coopmmr;
  int misses = 0, struck = 0;
  for (const auto& d : KeptSeeds(dirs, "trajectory.csv")) {
    try {
      const scenario::Scenario s = scenario::LoadScenario((d / "scenario.yaml").string());
      const verify::TrajectoryTable t = verify::ReadTrajectoryCsv((d / "trajectory.csv").string());
      const verify::VerifyReport r = verify::VerifyRun(s, t);
      const bool struck_in_run = r.min_dynamic_margin <= 0.0;
      const auto after = testing::StruckAfterTheEnd(s, t, s.planner.horizon, s.planner.dt);
      ++misses;
      struck += !struck_in_run && after.has_value();
      std::printf("%s: %s\n", d.filename().string().c_str(),
                  struck_in_run ? "struck in the run"
                  : after       ? fmt::format("a mover runs into the standing team {:.2f} s after the end", *after).c_str()
                                : "clear for T_h after the end");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", d.string().c_str(), e.what());
    }
  }
  std::printf("%d kept runs; %d not struck in the run but within T_h after its end\n", misses, struck);
  return 0;
}

// `stress route-timing`: per kept miss with movers, whether any timing
// along its route clears the true movers by d_safe_dyn, at the reference's
// pace and at the bases' top speed.
int RouteTiming(const std::vector<std::string>& dirs) {
  using namespace coopmmr;
  int runs = 0, none = 0, none_fast = 0;
  for (const auto& d : KeptSeeds(dirs, "scenario.yaml")) {
    try {
      const scenario::Scenario s = scenario::LoadScenario((d / "scenario.yaml").string());
      if (s.dynamic_obstacles.empty()) continue;
      const sim::PlannedScenario planned = sim::PlanScenario(s);
      if (!planned.plan.ok()) continue;
      const testing::RouteTimingSearch search(s, planned);
      const auto paced = search.Earliest(s.planner.d_safe_dyn, s.planner.v_op);
      const auto fast = search.Earliest(s.planner.d_safe_dyn, testing::TopBaseSpeed(s));
      ++runs;
      none += !paced;
      none_fast += !fast;
      auto said = [](const std::optional<double>& t) { return t ? fmt::format("arrives at {:.2f} s", *t) : std::string("none"); };
      std::printf("%s: at v_op %s; at top speed %s (reference %.2f s, max_time %.1f s)\n", d.filename().string().c_str(),
                  said(paced).c_str(), said(fast).c_str(), planned.plan.reference.duration(), s.planner.max_time);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", d.string().c_str(), e.what());
    }
  }
  std::printf("%d kept runs with movers and a plan; no timing along the route clears the movers by d_safe_dyn in %d at "
              "v_op, in %d at top speed\n", runs, none, none_fast);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  coopmmr::solver::RetainFreedMemory();  // as the CLI does: the same solve times
  using namespace coopmmr;
  CLI::App app{"Randomized stress: the offline batch (seeds 1..PLANS), then the closed-loop run + verify batch "
               "(seeds 100001..); or one run case's scenario YAML; or the closed-loop campaign."};
  int plans = 2000, batch_runs = 100;
  double room = 5.5;
  app.add_option("plans", plans, "offline plans")->capture_default_str()->check(CLI::Range(0, 10000000));
  app.add_option("runs", batch_runs, "closed-loop runs")->capture_default_str()->check(CLI::Range(0, 10000000));
  app.add_option("room", room, "room side, m (0: rooms scaled with 3-10 obstacles, as the plan batch)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  std::vector<double> yaml;
  app.add_option("--yaml", yaml, "SEED [ROOM_SIDE_M]: print one run case's scenario YAML (room default 5.5)")
      ->expected(1, 2)
      ->check(CLI::Range(0.0, 9007199254740992.0));  // seeds are exact in a double up to 2^53
  std::string map_yaml;
  const char* map_help = "a ROS map_server map (e.g. scenarios/maps/depot.yaml): scenarios on it "
                         "(RandomMapScenarioYaml: 4-12 m trips, movers crossing them) instead of random rooms";
  app.add_option("--map", map_yaml, map_help)->check(CLI::ExistingFile);
  double min_trip = scenario::RandomMapScenarioOptions{}.min_trip;
  const char* trip_help = "with --map: the least start-goal distance, m (smaller for small maps)";
  app.add_option("--min-trip", min_trip, trip_help)->capture_default_str()->check(CLI::Range(0.5, 1000.0));
  CLI::App* campaign = app.add_subcommand(
      "campaign", "the closed-loop campaign (issue 14): each run alone with the scenario's real-time solve caps, "
                  "reported by verdict, team size, base model and movers, with every miss's seed and cause");
  int runs = 200;
  unsigned long long first = 200001ULL;
  std::vector<std::string> settings;
  std::string keep;
  campaign->add_option("--keep", keep,
                       "write every miss's scenario.yaml, trajectory.csv and summary.json to DIR/seed_<seed>/ "
                       "(then: coopmmr verify DIR/seed_N/scenario.yaml DIR/seed_N)");
  campaign->add_option("--map", map_yaml, map_help)->check(CLI::ExistingFile);
  campaign->add_option("--min-trip", min_trip, trip_help)->capture_default_str()->check(CLI::Range(0.5, 1000.0));
  campaign->add_option("runs", runs, "runs")->capture_default_str()->check(CLI::Range(0, 10000000));
  campaign->add_option("first_seed", first, "first seed")->capture_default_str();
  campaign->add_option("room", room, "room side, m")->capture_default_str()->check(CLI::Range(0.0, 1000.0));
  campaign->add_option("settings", settings, "controller settings: " + SettingsList());
  CLI::App* after_end = app.add_subcommand(
      "after-end", "for every kept miss (campaign --keep DIR: DIR/seed_N/) that did not reach its goal: whether a mover "
                   "runs into the team standing where the run ended, within the scenario's T_h");
  std::vector<std::string> kept;
  after_end->add_option("dirs", kept, "campaign --keep directories")->required()->check(CLI::ExistingDirectory);
  CLI::App* route_timing = app.add_subcommand(
      "route-timing", "for every kept miss with movers: the earliest arrival of the formation, rigid, along its offline "
                      "route with the movers' futures known (waiting, hurrying, backing up), at the reference's pace v_op and at the bases' top speed; "
                      "'none' when no timing clears them (EarliestClearRouteTiming)");
  std::vector<std::string> timed;
  route_timing->add_option("dirs", timed, "campaign --keep directories")->required()->check(CLI::ExistingDirectory);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  const testing::ScenarioSource source = Source(map_yaml, room, min_trip);
  if (!yaml.empty()) {
    const auto seed = static_cast<unsigned long long>(yaml[0]);
    const double side = yaml.size() > 1 ? yaml[1] : 5.5;
    try {
      std::printf("%s", (map_yaml.empty() ? scenario::RandomScenarioYaml(seed, RunOptions(side)) : source(seed)).c_str());
    } catch (const scenario::ScenarioError& e) {  // a map with no room for such a trip
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    return 0;
  }
  if (after_end->parsed()) return AfterEnd(kept);
  if (route_timing->parsed()) return RouteTiming(timed);
  if (campaign->parsed()) {
    const Adjust adjust = ParseSettings(settings);  // the controller's defaults unless given
    std::vector<testing::StressCase> ran;
    for (unsigned long long seed = first; seed < first + static_cast<unsigned long long>(runs); ++seed) {
      ran.push_back(testing::StressRun(seed, source, 0.0, adjust, keep));
      const auto& c = ran.back();
      const std::string after =
          c.struck_after_end_s >= 0.0 ? fmt::format(" (a mover runs into the standing team {:.2f} s after the end)", c.struck_after_end_s) : "";
      std::fprintf(stderr, "[%zu/%d] seed %llu: %d robots (%s), %d movers: %s (%s) in %.1f s%s%s%s\n", ran.size(), runs, seed,
                   c.robots, c.holonomic ? "holonomic" : "diff. drive", c.dynamic_obstacles, testing::Verdict(c).c_str(),
                   c.outcome.c_str(), c.seconds, testing::Verdict(c) == "reached" ? "" : ": ",
                   testing::Verdict(c) == "reached" ? "" : c.detail.c_str(), after.c_str());
    }
    std::string given;
    for (const std::string& s : settings) given += " " + s;
    const std::string where = map_yaml.empty() ? fmt::format("room {:.1f} m, 2-4 obstacles", room) : "map " + map_yaml;
    std::printf("## Closed-loop campaign, seeds %llu..%llu (%s, real-time caps%s)\n\n%s", first,
                first + static_cast<unsigned long long>(runs) - 1, where.c_str(), given.c_str(),
                testing::CampaignReport(ran).c_str());
    return 0;
  }
  std::vector<testing::StressCase> planned;
  for (int seed = 1; seed <= plans; ++seed) planned.push_back(testing::StressPlan(static_cast<std::uint64_t>(seed), {}));
  std::printf("## Offline plan, seeds 1..%d (3-10 obstacles, 2-6 robots)\n\n%s\n", plans,
              testing::StressReport(planned).c_str());
  std::fflush(stdout);

  const scenario::RandomScenarioOptions o = RunOptions(room);
  std::vector<testing::StressCase> ran;
  std::vector<int> by_robots(7, 0), reached_by_robots(7, 0);
  for (int seed = 100001; seed <= 100000 + batch_runs; ++seed) {
    ran.push_back(testing::StressRun(static_cast<std::uint64_t>(seed), o));
    const auto& c = ran.back();
    std::fprintf(stderr, "seed %d: %d robots, %d dynamic, %s in %.1f s%s%s\n", seed, c.robots, c.dynamic_obstacles,
                 c.outcome.c_str(), c.seconds, c.unsafe ? " UNSAFE: " : "", c.unsafe ? c.detail.c_str() : "");
    if (c.robots >= 0 && c.robots < 7) {
      ++by_robots[static_cast<std::size_t>(c.robots)];
      reached_by_robots[static_cast<std::size_t>(c.robots)] += c.outcome == "reached";
    }
  }
  std::printf("## Closed-loop run + verify, seeds 100001..%d (room %.1f m, default solve caps)\n\n%s\n", 100000 + batch_runs, room,
              testing::StressReport(ran).c_str());
  std::printf("| robots | runs | reached |\n|---|---|---|\n");
  for (int r = 2; r <= 6; ++r) std::printf("| %d | %d | %d |\n", r, by_robots[static_cast<std::size_t>(r)], reached_by_robots[static_cast<std::size_t>(r)]);
  for (const auto& c : ran)
    if (c.outcome != "reached") std::printf("\nseed %llu (%d robots, %d dynamic): %s: %s\n", static_cast<unsigned long long>(c.seed), c.robots, c.dynamic_obstacles, c.outcome.c_str(), c.detail.c_str());
  return 0;
}
