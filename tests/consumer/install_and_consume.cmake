# ctest's install test, in script mode: installs the build into a fresh
# prefix, builds tests/consumer against it with find_package(coopmmr), runs
# it, and runs the installed CLI and Python module.
#   cmake -DBUILD=<build dir> -DSOURCE=<source dir> -DWORK=<scratch dir> -DPYTHON=<python3> -P install_and_consume.cmake
file(REMOVE_RECURSE "${WORK}")
set(prefix "${WORK}/prefix")
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "ok: ${ARGN}\n${out}")
endfunction()
step(${CMAKE_COMMAND} --install "${BUILD}" --prefix "${prefix}")
foreach(f include/coopmmr/sim/pipeline.hpp lib/libcoopmmr.a bin/coopmmr lib/cmake/coopmmr/coopmmrConfig.cmake
          lib/python3/dist-packages/coopmmr/__init__.py)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
step(${CMAKE_COMMAND} -S "${SOURCE}/tests/consumer" -B "${WORK}/consumer" -DCMAKE_BUILD_TYPE=Release
     "-DCMAKE_PREFIX_PATH=${prefix}")
step(${CMAKE_COMMAND} --build "${WORK}/consumer")
step("${WORK}/consumer/app" "${SOURCE}/scenarios/compare.yaml")
step("${prefix}/bin/coopmmr" scenarios)
step(${CMAKE_COMMAND} -E env "PYTHONPATH=${prefix}/lib/python3/dist-packages"
     "${PYTHON}" -c "import coopmmr; print(coopmmr.plan(coopmmr.Scenario.from_file('${SOURCE}/scenarios/compare.yaml')))")
file(REMOVE_RECURSE "${WORK}")
