#pragma once
// Checks of the offline plan's guarantees against exact geometry, written
// apart from the planner's own code paths (Boost predicates on the original
// polygons), for tests and benchmarks.

#include <string>
#include <vector>

#include "coopmmr/global/planner.hpp"

namespace coopmmr::testing {

struct PlanCheck {
  std::vector<std::string> failures;
  bool ok() const { return failures.empty(); }
  std::string Summary() const;
};

/// Every guarantee of the issue: path inside the workspace and at least r_f
/// from every obstacle and wall (minus `tol`); each region convex, A x <= b
/// consistent with its CCW vertices, holding its whole segment, inside the
/// workspace, with zero-area overlap with every obstacle; consecutive regions
/// overlapping (positive area when r_f > 0, else sharing their path vertex);
/// the reference inside the union of the regions.
PlanCheck CheckPlan(const global::GlobalProblem& problem, const global::GlobalPlan& plan, double tol = 1e-7);

}  // namespace coopmmr::testing
