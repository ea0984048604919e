#pragma once
// Reading and validating a scenario file (contract: the Scenario table).

#include <stdexcept>
#include <string>

#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::scenario {

/// An invalid scenario: names the file, the field path
/// (`robots[0].grasp.position`) and the YAML line (1-based; 0 when unknown).
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::string field, int line, std::string message);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_, field_, message_;
  int line_;
};

/// Parses YAML text into a Scenario and checks every field's presence, type,
/// finiteness and meaning, and the geometry (simple polygons, start and goal
/// inside the workspace and clear of obstacles). Does not check grasp
/// reachability (robot/formation.hpp does, as it needs kinematics).
/// @throws ScenarioError naming the first problem found.
Scenario ParseScenario(const std::string& yaml_text, const std::string& file_name);

/// The file's text, unparsed (for tools that edit a scenario, as import-map does).
/// @throws ScenarioError for a missing, unreadable or directory path.
std::string ReadScenarioText(const std::string& path);

/// Reads the file and parses it.
/// @throws ScenarioError, also for a missing or unreadable file.
Scenario LoadScenario(const std::string& path);

}  // namespace coopmmr::scenario
