# Generates a C++ source whose function returns a text file's contents, so
# the library carries it (the report template) without reading files at run
# time. Script mode:
#   cmake -DOUT=x.cpp -DSOURCE=page.html -DHEADER=h.hpp -DNAMESPACE=ns -DFUNCTION=F -P EmbedText.cmake
file(READ "${SOURCE}" text)
string(FIND "${text}" ")coopmmr_text\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${SOURCE} contains the raw-string delimiter")
endif()
file(WRITE "${OUT}.tmp"
  "// Generated from ${SOURCE} by cmake/EmbedText.cmake. Do not edit.\n"
  "#include \"${HEADER}\"\n"
  "namespace ${NAMESPACE} {\n"
  "const char* ${FUNCTION}() {\n"
  "  return R\"coopmmr_text(${text})coopmmr_text\";\n"
  "}\n"
  "}  // namespace ${NAMESPACE}\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
