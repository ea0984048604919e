# Most of the library's files include Boost.Geometry (through
# coopmmr/geometry/types.hpp), whose headers alone take about 4 s of CPU to
# parse. Precompiled once for the target, they are parsed once instead of in
# each of its 41 files. The tests do not use it: with it, GCC 12 reports its
# known -Warray-bounds false positive (std::string's operator+) in five test
# files, since the forced first include changes what gets inlined.
option(COOPMMR_PCH "Precompile the headers most of the library's files include" ON)

function(coopmmr_precompile target)
  if(COOPMMR_PCH AND NOT COOPMMR_FUZZ)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()
