// Plans a scenario through the installed library: exit 0 when a plan with
// regions comes back.
#include <coopmmr/scenario/load.hpp>
#include <coopmmr/sim/pipeline.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    const coopmmr::scenario::Scenario s = coopmmr::scenario::LoadScenario(argv[1]);
    const coopmmr::sim::PlannedScenario p = coopmmr::sim::PlanScenario(s);
    std::printf("%s: %s, path %.3f m, %zu regions\n", s.name.c_str(), p.plan.BriefReport().c_str(), p.plan.path_length,
                p.plan.regions.size());
    return p.plan.ok() && !p.plan.regions.empty() ? 0 : 1;
  } catch (const coopmmr::scenario::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
