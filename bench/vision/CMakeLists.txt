# Vision front-end benchmark (prints figures; never a timed test). Needs libjpeg to decode the
# Tsukuba frames; compares with OpenCV (goodFeaturesToTrack + calcOpticalFlowPyrLK) when found.
# With rbslam::port_file (its Tsukuba ground-truth reader) it also measures the epipolar error of
# both trackers' matches under the ground-truth poses.
if(RBSLAM_BARE_METAL)
  return()
endif()
find_package(JPEG QUIET)
if(NOT JPEG_FOUND)
  message(STATUS "bench/vision: libjpeg not found, rbslam_vision_bench not built")
  return()
endif()
add_executable(rbslam_vision_bench vision_bench.cc)
target_link_libraries(rbslam_vision_bench PRIVATE rbslam::vision JPEG::JPEG)
target_compile_definitions(rbslam_vision_bench PRIVATE
  RBSLAM_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
rbslam_relaxed(rbslam_vision_bench)
if(TARGET rbslam::port_file)
  target_link_libraries(rbslam_vision_bench PRIVATE rbslam::port_file)
  target_compile_definitions(rbslam_vision_bench PRIVATE RBSLAM_BENCH_GROUND_TRUTH=1)
else()
  message(STATUS "bench/vision: no rbslam::port_file, epipolar error under the ground truth not measured")
endif()
find_package(OpenCV QUIET COMPONENTS core imgproc video)
if(OpenCV_FOUND)
  message(STATUS "bench/vision: OpenCV ${OpenCV_VERSION} found, comparing")
  target_compile_definitions(rbslam_vision_bench PRIVATE RBSLAM_BENCH_OPENCV=1)
  target_link_libraries(rbslam_vision_bench PRIVATE ${OpenCV_LIBS})
  target_include_directories(rbslam_vision_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_options(rbslam_vision_bench PRIVATE -fexceptions)  # OpenCV's headers throw
else()
  message(STATUS "bench/vision: OpenCV not found, rbslam figures only")
endif()
