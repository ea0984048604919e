# OpenCV's core and imgproc from Debian's per-module package
# (libopencv-imgproc-dev). It ships no CMake config (only the libopencv-dev
# metapackage does, with ~130 packages of video, GUI and GDAL support we do
# not use), so this finds the headers and the two libraries and defines
# coopmmr::opencv. Not imgcodecs: it links GDAL and ~140 shared libraries,
# ~80 ms of start-up for every run of the program; images are read with
# libpng instead (src/scenario/raster_image.cpp).
find_path(COOPMMR_OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4)
find_library(COOPMMR_OPENCV_CORE opencv_core)
find_library(COOPMMR_OPENCV_IMGPROC opencv_imgproc)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CoopmmrOpenCV
  REQUIRED_VARS COOPMMR_OPENCV_INCLUDE_DIR COOPMMR_OPENCV_CORE COOPMMR_OPENCV_IMGPROC
  REASON_FAILURE_MESSAGE "install libopencv-imgproc-dev (scripts/setup.sh does)")

if(CoopmmrOpenCV_FOUND AND NOT TARGET coopmmr::opencv)
  add_library(coopmmr::opencv INTERFACE IMPORTED)
  # SYSTEM: OpenCV 4.6's headers warn under C++20 (enum arithmetic); not our code.
  set_target_properties(coopmmr::opencv PROPERTIES
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${COOPMMR_OPENCV_INCLUDE_DIR}"
    INTERFACE_INCLUDE_DIRECTORIES "${COOPMMR_OPENCV_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${COOPMMR_OPENCV_IMGPROC};${COOPMMR_OPENCV_CORE}")
endif()
