# The Python module: build/python/coopmmr (package + native _coopmmr), so
# `PYTHONPATH=build/python python3 -c "import coopmmr"` works from the build.
# NO_EXTRAS: no LTO (the library is not built with it) and no stripping.
pybind11_add_module(_coopmmr MODULE NO_EXTRAS bindings.cpp)
target_link_libraries(_coopmmr PRIVATE coopmmr)
set(COOPMMR_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/coopmmr)
set_target_properties(_coopmmr PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${COOPMMR_PYTHON_DIR})
add_custom_command(TARGET _coopmmr POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/coopmmr/__init__.py ${COOPMMR_PYTHON_DIR}/__init__.py
  VERBATIM)

# Installed beside the library, for PYTHONPATH=<prefix>/lib/python3/dist-packages.
set(COOPMMR_PYTHON_INSTALL_DIR lib/python3/dist-packages/coopmmr CACHE STRING "Where `cmake --install` puts the Python package")
install(TARGETS _coopmmr LIBRARY DESTINATION ${COOPMMR_PYTHON_INSTALL_DIR})
install(FILES coopmmr/__init__.py DESTINATION ${COOPMMR_PYTHON_INSTALL_DIR})

if(COOPMMR_BUILD_TESTS)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;COOPMMR_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 600)
endif()
