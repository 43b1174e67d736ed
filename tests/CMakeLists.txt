# doctest suites: one executable per core module, registered with ctest.
# rbslam_add_test_suite(<name> SOURCES <files> DEPS <targets> [SHARDS <label>=<patterns> ...]
#                       [STATISTICAL <label> ...])
# builds rbslam_<name>_tests from the given files plus the shared main (tests/support), and adds
# it to ctest. SHARDS splits the suite's slow cases into more ctest entries on hosted targets, so
# that `ctest -j` runs them side by side (under qemu-user the statistical cases take minutes):
# each <label>=<patterns> (doctest wildcards, comma-separated) becomes the ctest entry
# <name>_<label> running only those cases, and <name> runs the rest. A shard that matches no case
# fails (a renamed case must not silently stop running). Bare-metal targets get one entry: their
# test programs take no arguments.
# STATISTICAL names shards of quality measurements (hundreds of trials against a success count):
# they run where the suite runs natively and optimised (host-release, host-asan). Under qemu-user
# and in Debug builds they took 2-4.5 min each, so there they are not registered and the main
# entry still excludes them; the exact, error and capacity cases run everywhere.
find_package(doctest REQUIRED)

add_library(rbslam_test_support STATIC support/test_main.cc support/alloc_guard.cc)
target_include_directories(rbslam_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rbslam_test_support PUBLIC doctest::doctest rbslam::base)
target_compile_definitions(rbslam_test_support PUBLIC DOCTEST_CONFIG_NO_EXCEPTIONS_BUT_WITH_ALL_ASSERTS)
if(RBSLAM_BARE_METAL)  # newlib has no sigaltstack/POSIX signals, and there are no threads
  target_compile_definitions(rbslam_test_support PUBLIC
    DOCTEST_CONFIG_NO_POSIX_SIGNALS DOCTEST_CONFIG_NO_MULTITHREADING)
endif()
rbslam_relaxed(rbslam_test_support)

function(rbslam_add_test_suite name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS;SHARDS;STATISTICAL" ${ARGN})
  add_executable(rbslam_${name}_tests ${T_SOURCES})
  target_link_libraries(rbslam_${name}_tests PRIVATE rbslam_test_support ${T_DEPS})
  rbslam_relaxed(rbslam_${name}_tests)
  if(COMMAND rbslam_target_executable)   # bare-metal: link the board support
    rbslam_target_executable(rbslam_${name}_tests)
  endif()
  if(NOT T_SHARDS OR RBSLAM_BARE_METAL)
    add_test(NAME ${name} COMMAND rbslam_${name}_tests)
    return()
  endif()
  set(_statistical_here ON)
  if(CMAKE_CROSSCOMPILING OR CMAKE_BUILD_TYPE STREQUAL "Debug")
    set(_statistical_here OFF)
  endif()
  set(_all "")
  set(_labels "")
  foreach(_shard IN LISTS T_SHARDS)
    string(FIND "${_shard}" "=" _eq)
    if(_eq LESS 1)
      message(FATAL_ERROR "rbslam_add_test_suite(${name}): shard '${_shard}' is not <label>=<patterns>")
    endif()
    string(SUBSTRING "${_shard}" 0 ${_eq} _label)
    math(EXPR _from "${_eq} + 1")
    string(SUBSTRING "${_shard}" ${_from} -1 _patterns)
    list(APPEND _labels ${_label})
    string(APPEND _all ",${_patterns}")
    if(NOT _statistical_here AND _label IN_LIST T_STATISTICAL)
      continue()
    endif()
    add_test(NAME ${name}_${_label} COMMAND rbslam_${name}_tests "--test-case=${_patterns}")
    set_tests_properties(${name}_${_label} PROPERTIES FAIL_REGULAR_EXPRESSION "test cases: +0 [|]")
  endforeach()
  foreach(_label IN LISTS T_STATISTICAL)
    if(NOT _label IN_LIST _labels)
      message(FATAL_ERROR "rbslam_add_test_suite(${name}): STATISTICAL '${_label}' is not a shard")
    endif()
  endforeach()
  string(SUBSTRING "${_all}" 1 -1 _all)
  add_test(NAME ${name} COMMAND rbslam_${name}_tests "--test-case-exclude=${_all}")
endfunction()

file(GLOB _suite_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir IN LISTS _suite_dirs)
  if(NOT _dir STREQUAL "support" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
