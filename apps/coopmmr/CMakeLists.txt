file(GLOB COOPMMR_SCENARIO_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
list(SORT COOPMMR_SCENARIO_FILES)
list(JOIN COOPMMR_SCENARIO_FILES "|" COOPMMR_SCENARIO_ARG)
set(EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)
add_custom_command(
  OUTPUT ${EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED} "-DSOURCES=${COOPMMR_SCENARIO_ARG}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedScenarios.cmake
  DEPENDS ${COOPMMR_SCENARIO_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedScenarios.cmake
  COMMENT "Embedding built-in scenarios"
  VERBATIM)

add_library(coopmmr_app STATIC ${EMBEDDED} commands.cpp progress.cpp)
target_include_directories(coopmmr_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopmmr_app PUBLIC coopmmr CLI11::CLI11)
coopmmr_warnings(coopmmr_app)

add_executable(coopmmr_cli main.cpp)
set_target_properties(coopmmr_cli PROPERTIES OUTPUT_NAME coopmmr)
target_link_libraries(coopmmr_cli PRIVATE coopmmr_app)
coopmmr_warnings(coopmmr_cli)
