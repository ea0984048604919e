# Most of our files include Boost.Geometry (through
# coopmmr/geometry/types.hpp), whose headers alone take about 4 s of CPU to
# parse, and every test includes GoogleTest's. Precompiled once per target
# (the library, the test program), they are parsed once instead of in each
# file. Tests build paths by appending (support/source_path.hpp): with the
# forced first include, chains of std::string operator+ set off GCC 12's
# known -Warray-bounds false positive.
option(COOPMMR_PCH "Precompile the headers most files include" ON)

# coopmmr_precompile(target [more headers...]): types.hpp and the others.
function(coopmmr_precompile target)
  if(COOPMMR_PCH AND NOT COOPMMR_FUZZ)
    target_precompile_headers(${target} PRIVATE ${PROJECT_SOURCE_DIR}/include/coopmmr/geometry/types.hpp ${ARGN})
  endif()
endfunction()
