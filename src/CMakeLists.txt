# The report page is compiled in, so a run writes it from anywhere.
set(EMBEDDED_REPORT ${CMAKE_CURRENT_BINARY_DIR}/embedded_report.cpp)
add_custom_command(
  OUTPUT ${EMBEDDED_REPORT}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_REPORT} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/io/report/report.html
          -DHEADER=${CMAKE_CURRENT_SOURCE_DIR}/io/embedded_report.hpp -DNAMESPACE=coopmmr::io -DFUNCTION=ReportTemplate
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/report/report.html ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the report template"
  VERBATIM)

# Geometry, scenarios, kinematics and the offline planner: all the fuzz build needs.
set(COOPMMR_CORE_SOURCES
  geometry/polygon.cpp
  geometry/hpolygon.cpp
  geometry/ellipse.cpp
  geometry/dilation.cpp
  geometry/visibility_graph.cpp
  geometry/visibility_polygon.cpp
  geometry/convexify.cpp
  geometry/half_plane_cut.cpp
  geometry/polygon_union.cpp
  geometry/convex_partition.cpp
  geometry/box_tree.cpp
  geometry/region_locator.cpp
  scenario/dynamic_obstacle.cpp
  scenario/load.cpp
  scenario/random_map.cpp
  scenario/random_scenario.cpp
  scenario/random_team.cpp
  scenario/random_map_scenario.cpp
  robot/kinematics.cpp
  robot/formation.cpp
  global/reference.cpp
  global/planner.cpp
  global/from_scenario.cpp
)
# The NMPC, the closed loop, the verifier and the output files.
set(COOPMMR_RUN_SOURCES
  io/atomic_file.cpp
  io/plan_json.cpp
  io/plan_svg.cpp
  nmpc/collision_model.cpp
  nmpc/formation_model.cpp
  nmpc/horizon_nlp.cpp
  nmpc/stage_derivatives.cpp
  nmpc/static_discs.cpp
  nmpc/obstacle_clearance.cpp
  nmpc/yaw_reference.cpp
  nmpc/patrol_memory.cpp
  nmpc/controller.cpp
  sim/from_scenario.cpp
  sim/closed_loop.cpp
  verify/verify.cpp
  geometry/cell_cover.cpp
  scenario/raster_image.cpp
  scenario/occupancy_map.cpp
  scenario/import_map.cpp
  io/map_underlay.cpp
  io/run_outputs.cpp
  io/scene.cpp
  io/report_html.cpp
  io/snapshot_png.cpp
  sim/pipeline.cpp
  ${EMBEDDED_REPORT}
)
if(COOPMMR_FUZZ)
  add_library(coopmmr ${COOPMMR_CORE_SOURCES})
else()
  # The NLP solvers: problem-agnostic (an Nlp in, a SolveResult out), so
  # their own library, which links nothing of robots or scenarios.
  add_library(coopmmr_solver
    solver/nlp_solver.cpp
    solver/box.cpp
    solver/kkt_system.cpp
    solver/restoration_nlp.cpp
    solver/interior_point_solver.cpp
    solver/ipopt_solver.cpp
    solver/retained_memory.cpp)
  add_library(coopmmr::solver ALIAS coopmmr_solver)
  target_include_directories(coopmmr_solver PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(coopmmr_solver PUBLIC Eigen3::Eigen PRIVATE PkgConfig::IPOPT)
  set_target_properties(coopmmr_solver PROPERTIES EXPORT_NAME solver)
  target_compile_definitions(coopmmr_solver PUBLIC EIGEN_INITIALIZE_MATRICES_BY_ZERO)
  coopmmr_warnings(coopmmr_solver)

  add_library(coopmmr ${COOPMMR_CORE_SOURCES} ${COOPMMR_RUN_SOURCES})
  target_link_libraries(coopmmr PUBLIC coopmmr_solver)
endif()
add_library(coopmmr::coopmmr ALIAS coopmmr)
target_include_directories(coopmmr PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(coopmmr PUBLIC Eigen3::Eigen Boost::boost fmt::fmt Threads::Threads
                      PRIVATE yaml-cpp nlohmann_json::nlohmann_json PkgConfig::CAIRO coopmmr::opencv PNG::PNG)
target_include_directories(coopmmr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io)
# Boost.Geometry default-constructs points; Eigen would leave them
# uninitialised. Zeroing costs nothing measurable here and removes that UB.
target_compile_definitions(coopmmr PUBLIC BOOST_ALLOW_DEPRECATED_HEADERS EIGEN_INITIALIZE_MATRICES_BY_ZERO
                           # Boost 1.74 otherwise snaps overlay points to an integer grid
                           # (~1e-5 m here); later Boost releases drop that by default.
                           BOOST_GEOMETRY_NO_ROBUSTNESS)
coopmmr_warnings(coopmmr)
coopmmr_precompile(coopmmr)
