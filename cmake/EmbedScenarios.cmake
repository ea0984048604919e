# Generates a C++ source holding every scenarios/*.yaml as a string, so the
# program runs its built-in scenarios from any directory.
# Invoked in script mode: cmake -DOUT=... -DSOURCES="a;b" -P EmbedScenarios.cmake
string(REPLACE "|" ";" SOURCES "${SOURCES}")
set(body "// Generated from scenarios/*.yaml by cmake/EmbedScenarios.cmake. Do not edit.\n#include \"builtin_scenarios.hpp\"\nnamespace coopmmr::app {\nconst std::vector<BuiltinScenario>& BuiltinScenarios() {\n  static const std::vector<BuiltinScenario> all = {\n")
foreach(src IN LISTS SOURCES)
  get_filename_component(name "${src}" NAME_WE)
  file(READ "${src}" text)
  set(body "${body}    {\"${name}\", R\"coopmmr_yaml(${text})coopmmr_yaml\"},\n")
endforeach()
set(body "${body}  };\n  return all;\n}\n}  // namespace coopmmr::app\n")
file(WRITE "${OUT}.tmp" "${body}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
