# Finds the OpenCV 4 component libraries qmocap uses and creates imported
# targets opencv_core, opencv_imgproc, opencv_imgcodecs, opencv_video and
# opencv_videoio. Debian ships OpenCVConfig.cmake only in the libopencv-dev
# metapackage, which drags in Qt5, VTK and OpenMPI; the component -dev packages
# carry the headers and libraries, which is all this module needs. If a full
# OpenCV config is present it is used instead.
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs video videoio)
if(OpenCV_FOUND)
  set(QmocapOpenCV_FOUND TRUE)
  return()
endif()

find_path(QMOCAP_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(_qmocap_cv_vars QMOCAP_OPENCV_INCLUDE_DIR)
foreach(_c core imgproc imgcodecs video videoio)
  find_library(QMOCAP_OPENCV_${_c}_LIBRARY opencv_${_c})
  list(APPEND _qmocap_cv_vars QMOCAP_OPENCV_${_c}_LIBRARY)
endforeach()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(QmocapOpenCV REQUIRED_VARS ${_qmocap_cv_vars})

if(QmocapOpenCV_FOUND)
  foreach(_c core imgproc imgcodecs video videoio)
    if(NOT TARGET opencv_${_c})
      add_library(opencv_${_c} UNKNOWN IMPORTED)
      set_target_properties(opencv_${_c} PROPERTIES
        IMPORTED_LOCATION "${QMOCAP_OPENCV_${_c}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${QMOCAP_OPENCV_INCLUDE_DIR}")
    endif()
  endforeach()
endif()
