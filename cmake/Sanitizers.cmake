# -DCOOPMMR_SANITIZE=ON builds everything with ASan + UBSan; any report aborts
# the process so a test that triggers one fails.
if(COOPMMR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
