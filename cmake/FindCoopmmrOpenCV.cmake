# OpenCV's core, imgproc and imgcodecs, from Debian's per-module packages
# (libopencv-imgproc-dev, libopencv-imgcodecs-dev). Those ship no CMake
# config (only the libopencv-dev metapackage does, with ~130 packages of
# video, GUI and GDAL support we do not use), so this finds the headers and
# the three libraries and defines coopmmr::opencv.
find_path(COOPMMR_OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4)
find_library(COOPMMR_OPENCV_CORE opencv_core)
find_library(COOPMMR_OPENCV_IMGPROC opencv_imgproc)
find_library(COOPMMR_OPENCV_IMGCODECS opencv_imgcodecs)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CoopmmrOpenCV
  REQUIRED_VARS COOPMMR_OPENCV_INCLUDE_DIR COOPMMR_OPENCV_CORE COOPMMR_OPENCV_IMGPROC COOPMMR_OPENCV_IMGCODECS
  REASON_FAILURE_MESSAGE "install libopencv-imgproc-dev and libopencv-imgcodecs-dev (scripts/setup.sh does)")

if(CoopmmrOpenCV_FOUND AND NOT TARGET coopmmr::opencv)
  add_library(coopmmr::opencv INTERFACE IMPORTED)
  # SYSTEM: OpenCV 4.6's headers warn under C++20 (enum arithmetic); not our code.
  set_target_properties(coopmmr::opencv PROPERTIES
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${COOPMMR_OPENCV_INCLUDE_DIR}"
    INTERFACE_INCLUDE_DIRECTORIES "${COOPMMR_OPENCV_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${COOPMMR_OPENCV_IMGCODECS};${COOPMMR_OPENCV_IMGPROC};${COOPMMR_OPENCV_CORE}")
endif()
