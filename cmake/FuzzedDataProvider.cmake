# COOPMMR_FDP_HEADER: clang's fuzzer/FuzzedDataProvider.h (Debian
# libclang-rt-14-dev), included by its full path so that a GCC build does
# not pick up clang's other headers from that directory. Empty when absent.
file(GLOB COOPMMR_FDP_CANDIDATES /usr/lib/llvm-*/lib/clang/*/include/fuzzer/FuzzedDataProvider.h)
set(COOPMMR_FDP_HEADER "")
if(COOPMMR_FDP_CANDIDATES)
  list(GET COOPMMR_FDP_CANDIDATES 0 COOPMMR_FDP_HEADER)
endif()
