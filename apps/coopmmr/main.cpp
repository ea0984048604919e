// coopmmr: the command line. It only parses arguments and calls commands.cpp.

#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace coopmmr::app;
  CLI::App app{
      "coopmmr: plans how several mobile manipulators carry one rigid object together through a room with "
      "static and moving obstacles.\n\n"
      "Exit status: 0 success, 1 the problem has no solution (files still written, with the reason),\n"
      "2 invalid input (nothing written; the message names file, field and line).\n"};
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

  auto* list = app.add_subcommand("scenarios", "List the built-in scenarios.\nExample: coopmmr scenarios");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitInvalid;
  }
  try {
    if (*plan) return PlanCommand(scenario, out_dir, verbosity);
    if (*list) return ListScenariosCommand();
  } catch (const std::exception& e) {
    std::cerr << "coopmmr: internal error: " << e.what() << "\n";
    return kExitNoSolution;
  }
  return kExitInvalid;
}
