# Every target of ours compiles clean under these; third-party headers are
# included as SYSTEM so their warnings are not ours.
function(coopmmr_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                         -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
                         -Woverloaded-virtual)
endfunction()
