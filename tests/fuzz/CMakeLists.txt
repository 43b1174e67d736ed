# libFuzzer targets, one per parser: CARMEN, BreezySLAM, the line reader over plain
# and gzip input, the two-view matches file, the PNG / JPEG / PNM decoders, the TUM / EuRoC /
# Tsukuba ground-truth readers, the EuRoC IMU / sensor.yaml readers and the evaluator's landmark
# rows (examples/mono_eval's landmark_io.cc, compiled in). Built only when the
# C++ compiler is clang with libFuzzer (-fsanitize=fuzzer); elsewhere this folder does nothing.
# scripts/fuzz.sh configures such a build (-DRBSLAM_FUZZ=ON instruments the libraries too),
# writes the seed corpus (rbslam_fuzz_seeds) and runs every target for a bounded time.
if(RBSLAM_BARE_METAL OR CMAKE_CROSSCOMPILING OR NOT TARGET rbslam::port_file)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  return()
endif()
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]] RBSLAM_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT RBSLAM_HAVE_LIBFUZZER)
  return()
endif()
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(ZLIB REQUIRED)

set(RBSLAM_FUZZ_TARGETS carmen breezy line_reader_plain line_reader_gzip matches png jpeg pnm
    ground_truth euroc landmarks)
set(_all)
foreach(_t IN LISTS RBSLAM_FUZZ_TARGETS)
  add_executable(rbslam_fuzz_${_t} fuzz_${_t}.cc)
  target_link_libraries(rbslam_fuzz_${_t} PRIVATE rbslam::port_file ZLIB::ZLIB)
  rbslam_relaxed(rbslam_fuzz_${_t})
  target_compile_options(rbslam_fuzz_${_t} PRIVATE -fsanitize=fuzzer,address,undefined
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(rbslam_fuzz_${_t} PRIVATE -fsanitize=fuzzer,address,undefined)
  list(APPEND _all rbslam_fuzz_${_t})
endforeach()
set(_eval ${PROJECT_SOURCE_DIR}/examples/mono_eval)
target_sources(rbslam_fuzz_landmarks PRIVATE ${_eval}/src/landmark_io.cc)
target_include_directories(rbslam_fuzz_landmarks PRIVATE ${_eval}/include ${_eval}/src)
add_executable(rbslam_fuzz_seeds make_seeds.cc)
target_include_directories(rbslam_fuzz_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../port_file)
target_link_libraries(rbslam_fuzz_seeds PRIVATE ZLIB::ZLIB PNG::PNG JPEG::JPEG)
rbslam_relaxed(rbslam_fuzz_seeds)
add_custom_target(rbslam_fuzz DEPENDS ${_all} rbslam_fuzz_seeds)
# The list for scripts/fuzz.sh.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${RBSLAM_FUZZ_TARGETS}\n")
