// coopmmr: the command line. It only parses arguments and calls commands.cpp.

#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "coopmmr/solver/retained_memory.hpp"

int main(int argc, char** argv) {
  using namespace coopmmr::app;
  // The closed loop frees and rebuilds its solver's buffers every horizon.
  coopmmr::solver::RetainFreedMemory();
  CLI::App app{
      "coopmmr: plans how several mobile manipulators carry one rigid object together through a room with "
      "static and moving obstacles.\n\n"
      "Exit status: 0 success, 1 the problem has no solution (files still written, with the reason),\n"
      "2 invalid input (nothing written; the message names file, field and line).\n"};
  app.footer(
      "\nExamples:\n"
      "  coopmmr run --out out/default                      the built-in paper_sim; open out/default/report.html\n"
      "  coopmmr plan scenarios/compare.yaml --out out/c    offline stage only\n"
      "  coopmmr run compare --out out/c --snapshots 0,20   a built-in scenario, with PNG top views\n"
      "  coopmmr verify compare out/c                       independent check of a run\n"
      "  coopmmr scenarios                                  the built-in scenarios\n"
      "  coopmmr import-map map.yaml --template compare --start 2,2 --goal 27,12 --out s.yaml   a SLAM map\n"
      "Run `coopmmr SUBCOMMAND --help` for each one's options.");
  app.require_subcommand(1);
  Verbosity verbosity;
  app.add_flag("-q,--quiet", verbosity.quiet, "Print nothing but errors");
  app.add_flag("-v,--verbose", verbosity.verbose, "Print every stage's details");

  std::string scenario, out_dir;
  auto* plan = app.add_subcommand("plan",
                                  "Offline stage only: dilated obstacles, shortest path, convex regions, reference.\n"
                                  "Writes DIR/plan.json and DIR/plan.svg.\n"
                                  "Example: coopmmr plan scenarios/paper_sim.yaml --out out/paper_sim");
  plan->add_option("scenario", scenario, "Scenario YAML file, or the name of a built-in one (see `coopmmr scenarios`)")
      ->required();
  plan->add_option("--out", out_dir, "Directory for the result files (created if missing)")->required();
  plan->add_flag("-q,--quiet", verbosity.quiet, "Print nothing but errors");
  plan->add_flag("-v,--verbose", verbosity.verbose, "Print every stage's details");
  bool plan_reproducible = false;
  plan->add_flag("--reproducible", plan_reproducible,
                 "Write timing_s as zeros, so plan.json is byte-identical on every run");
  int plan_threads = coopmmr::global::GlobalPlannerOptions{}.threads;
  const char* threads_help =
      "Threads the offline stage may use (1 keeps it on one core). The plan is the same\n"
      "for any value; maps of fewer than 500 obstacle vertices use one.";
  plan->add_option("--threads", plan_threads, threads_help)->check(CLI::Range(1, 1024))->capture_default_str();

  std::string run_scenario, run_dir;
  auto* run = app.add_subcommand(
      "run",
      "Offline stage, then the closed-loop receding-horizon NMPC run to the goal.\n"
      "Writes DIR/plan.json, plan.svg, trajectory.csv (one row per dt), summary.json\n"
      "(margins measured exactly on the executed motion, solve time per horizon) and\n"
      "report.html (open it in a browser: animated top view, margins, timings, inputs).\n"
      "Progress goes to stderr: a bar with ETA on a terminal, one line per horizon otherwise.\n"
      "Without SCENARIO it runs the built-in paper_sim.\n"
      "Example: coopmmr run scenarios/compare.yaml --out out/compare --snapshots 0,20,40");
  run->add_option("scenario", run_scenario, "Scenario YAML file or built-in name (default: paper_sim)");
  run->add_option("--out", run_dir, "Directory for the result files (created if missing)")->required();
  run->add_flag("-q,--quiet", verbosity.quiet, "Print nothing but errors");
  run->add_flag("-v,--verbose", verbosity.verbose, "Print the verification table too");
  RunFlags run_flags;
  run->add_option("--snapshots", run_flags.snapshots,
                  "Comma-separated times (s) of PNG top views to write, e.g. 0,32.5,40.5,79\n"
                  "(DIR/snapshot_t0032.50.png; a time after arrival shows the last row)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--reproducible", run_flags.reproducible,
                "Byte-identical plan.json and trajectory.csv on every run and machine: solves end on\n"
                "iteration limits only (no CPU-time caps; not real time), timing_s written as zeros");
  run->add_option("--solve-time-cap", run_flags.solve_time_cap,
                  "Seconds (wall clock) each horizon's solves may take together, every fallback program and\n"
                  "NLP set-up included (default: 0.9 T_e; planning from rest 30 s, or 0.9 T_e when T_e = dt).\n"
                  "It caps plans from rest too: one out of time goes on next period while the team stands.\n"
                  "A larger cap is not real time; it is for slow machines and instrumented builds.")
      ->check(CLI::PositiveNumber);
  run->add_option("--standing-safe", run_flags.standing_safe_seconds,
                  "Seconds S: every executed part must end where the team, if later plans failed and it\n"
                  "stood there, stays clear of each moving obstacle going on, stopping or turning back along\n"
                  "its line for S s more (default off: the paper's constant-velocity prediction only).\n"
                  "Fewer strikes on a stopped team, fewer arrivals: see docs/algorithms.md section 13.")
      ->check(CLI::PositiveNumber);
  run->add_flag("--no-preparation", run_flags.no_preparation,
                "Solve each horizon only once it starts, as the paper does. By default the next horizon's\n"
                "plan is prepared while the current one executes its T_e, for where it ends and the movers\n"
                "as predicted; a horizon that starts as predicted then only corrects it (advanced-step NMPC).\n"
                "summary.json gives solve_time_s (the wait once a horizon starts, set-up included) and\n"
                "preparation_time_s (spent before it, while the last plan ran) apart.");
  run->add_option("--threads", run_flags.threads, threads_help)->check(CLI::Range(1, 1024))->capture_default_str();

  std::string verify_scenario, verify_dir;
  auto* verify = app.add_subcommand(
      "verify",
      "Check a run directory against its scenario, independently of the planner: exact polygons of\n"
      "bases, object and arm links against obstacles, border and the true dynamic obstacles (rows and\n"
      "sub-steps), RK4 consistency, limits, grasp. Prints a table; exit 0 only when all hold.\n"
      "Example: coopmmr verify scenarios/compare.yaml out/compare");
  verify->add_option("scenario", verify_scenario, "Scenario YAML file or built-in name")->required();
  verify->add_option("dir", verify_dir, "Run directory holding trajectory.csv")->required();
  verify->add_flag("-q,--quiet", verbosity.quiet, "Print the table only when a check fails");

  std::string map_yaml, unknown = "obstacle";
  ImportMapFlags import_flags;
  auto* import_map = app.add_subcommand(
      "import-map",
      "A scenario from a ROS map_server occupancy map (image + YAML): every non-free cell (occupied,\n"
      "scale-mode partial, and unknown unless --unknown free) is covered by simple polygons that hug the\n"
      "cells within --tolerance; the workspace is the map's extent; robots, object, planner and dynamic\n"
      "obstacles come from the template; the object's start and goal x, y from the flags (z, yaw from the\n"
      "template). Cells are read as map_server reads them (mode trinary by default, scale or raw).\n"
      "The report of a run on the result draws the map's cells faintly under the polygons.\n"
      "Exit 2, nothing written: unreadable map or image, a missing or bad field, origin yaw not 0,\n"
      "start or goal outside the map or in a blocked cell.\n"
      "Example: coopmmr import-map maps/depot.yaml --template compare --start 2,2 --goal 27,12 --out depot.yaml");
  import_map->add_option("map", map_yaml, "The map_server YAML file (its `image` is read relative to it)")->required();
  import_map->add_option("--template", import_flags.template_scenario,
                         "Scenario file or built-in name giving robots, object, planner and dynamic obstacles")
      ->required();
  import_map->add_option("--start", import_flags.start, "The object's start X,Y in the map frame (m)")
      ->required()->delimiter(',')->expected(2);
  import_map->add_option("--goal", import_flags.goal, "The object's goal X,Y in the map frame (m)")
      ->required()->delimiter(',')->expected(2);
  import_map->add_option("--out", import_flags.out, "The scenario YAML file to write (folders created if missing)")
      ->required();
  import_map->add_option("--unknown", unknown, "Unknown cells are obstacles (default) or free")
      ->check(CLI::IsMember({"obstacle", "free"}));
  import_map->add_option("--tolerance", import_flags.tolerance,
                         "How far (m) a polygon may reach beyond its cells to save vertices (default: one cell)")
      ->check(CLI::NonNegativeNumber);
  import_map->add_flag("-q,--quiet", verbosity.quiet, "Print nothing but errors");

  auto* list = app.add_subcommand("scenarios", "List the built-in scenarios.\nExample: coopmmr scenarios");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitInvalid;
  }
  try {
    if (*plan) return PlanCommand(scenario, out_dir, verbosity, plan_reproducible, plan_threads);
    if (*run) return RunCommand(run_scenario, run_dir, verbosity, run_flags);
    if (*verify) return VerifyCommand(verify_scenario, verify_dir, verbosity);
    if (*list) return ListScenariosCommand();
    if (*import_map) {
      import_flags.unknown_free = unknown == "free";
      return ImportMapCommand(map_yaml, import_flags, verbosity);
    }
  } catch (const std::exception& e) {
    std::cerr << "coopmmr: internal error: " << e.what() << "\n";
    return kExitNoSolution;
  }
  return kExitInvalid;
}
