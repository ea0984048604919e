#pragma once
// Seeded random scenarios for stress tests and benchmarks: clutter with
// convex and concave obstacles (a RandomMap), 2 to 6 robots of the paper's
// type around an object of one of several shapes, 0 to 3 dynamic obstacles
// crossing the room. The result is scenario YAML text in the contract's
// format, so it goes through the same loader as a user's file and a failing
// case can be saved and replayed with `coopmmr run`.

#include <cstdint>
#include <string>

namespace coopmmr::scenario {

struct RandomScenarioOptions {
  int min_robots = 2;             ///< Default 2.
  int max_robots = 6;             ///< Default 6.
  int min_obstacles = 3;          ///< Default 3.
  int max_obstacles = 10;         ///< Default 10.
  int max_dynamic_obstacles = 3;  ///< 0 to this many. Default 3.
  double holonomic_fraction = 0.3;  ///< share of teams with holonomic bases. Default 0.3.
  /// Side of the square room, m; <= 0 scales it with the obstacle count (as
  /// RandomMap). Default 0.
  double workspace_size = 0.0;
};

/// The same seed and options give the same text on every platform. The
/// start and goal are clear of obstacles and walls by the formation's
/// estimated radius plus a margin, and so is the start of every mover over
/// its first 5 s (plus its radius and d_safe_dyn); that a path joins them is
/// likely but not guaranteed (the planner says when not).
std::string RandomScenarioYaml(std::uint64_t seed, const RandomScenarioOptions& options = {});

}  // namespace coopmmr::scenario
