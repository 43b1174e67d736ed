# rbslam::port_v4l2 — Linux V4L2 video capture as a port_file::FrameSource (GREY, YUYV, MJPEG
# to 8-bit grey, mmap streaming), the fake device behind its syscall seam
# (rbslam::port_v4l2_testing) and the rbslam_v4l2_probe tool. Needs Linux, <linux/videodev2.h>,
# rbslam::port_file and libjpeg (the fake's MJPEG encoder).
if(RBSLAM_BARE_METAL)
  return()
endif()
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  message(STATUS "rbslam::port_v4l2 skipped: not Linux")
  return()
endif()
include(CheckIncludeFile)
check_include_file(linux/videodev2.h RBSLAM_HAVE_LINUX_VIDEODEV2_H)
if(NOT RBSLAM_HAVE_LINUX_VIDEODEV2_H)
  message(STATUS "rbslam::port_v4l2 skipped: no <linux/videodev2.h>")
  return()
endif()
if(NOT TARGET rbslam::port_file)
  message(STATUS "rbslam::port_v4l2 skipped: rbslam::port_file is not built for this target")
  return()
endif()
find_package(JPEG QUIET)
if(NOT JPEG_FOUND)
  message(STATUS "rbslam::port_v4l2 skipped: no libjpeg for this target")
  return()
endif()

add_library(rbslam_port_v4l2 STATIC
  src/v4l2_syscalls.cc
  src/v4l2_status.cc
  src/v4l2_device_info.cc
  src/pixel_convert.cc
  src/mjpeg_decode.cc
  src/v4l2_camera.cc
)
add_library(rbslam::port_v4l2 ALIAS rbslam_port_v4l2)
target_include_directories(rbslam_port_v4l2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rbslam_port_v4l2 PUBLIC rbslam::port_file)
rbslam_strict(rbslam_port_v4l2)

# The in-memory device for tests and `rbslam_v4l2_probe --fake` (uses the heap and libjpeg).
add_library(rbslam_port_v4l2_testing STATIC testing/fake_v4l2_device.cc)
add_library(rbslam::port_v4l2_testing ALIAS rbslam_port_v4l2_testing)
target_include_directories(rbslam_port_v4l2_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing)
target_link_libraries(rbslam_port_v4l2_testing PUBLIC rbslam::port_v4l2 PRIVATE JPEG::JPEG)
rbslam_strict(rbslam_port_v4l2_testing)

# rbslam_v4l2_probe DEVICE [--frames N --out DIR]: capabilities, formats, frames as PGM.
add_executable(rbslam_v4l2_probe tools/v4l2_probe.cc)
target_link_libraries(rbslam_v4l2_probe PRIVATE rbslam::port_v4l2 rbslam::port_v4l2_testing)
rbslam_relaxed(rbslam_v4l2_probe)
