# rbslam_two_view: the pose-search command-line tool; rbslam_two_view_synth: fixture maker.
if(RBSLAM_BARE_METAL)
  return()
endif()

add_executable(rbslam_two_view two_view_main.cc)
target_link_libraries(rbslam_two_view PRIVATE rbslam::mono)
rbslam_relaxed(rbslam_two_view)

add_executable(rbslam_two_view_synth make_synthetic_matches.cc)
target_include_directories(rbslam_two_view_synth PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(rbslam_two_view_synth PRIVATE rbslam::mono)
rbslam_relaxed(rbslam_two_view_synth)

if(RBSLAM_BUILD_TESTS)
  # Each case runs the CLI through check_cli.cmake, which asserts the exit code and a regex on
  # the combined output (so a bad-input case must fail AND name the file and line).
  set(_data ${PROJECT_SOURCE_DIR}/tests/mono/data)
  set(_cam --fx 300 --fy 300 --cx 159.5 --cy 119.5)
  function(rbslam_two_view_case name expect_rc regex)
    add_test(NAME two_view_${name}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rbslam_two_view>
                     "-DARGS=${ARGN}" -DEXPECT_RC=${expect_rc} "-DREGEX=${regex}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake)
  endfunction()
  # Good inputs: the best hypothesis must match the truth written in the fixture header.
  rbslam_two_view_case(good 0 "expect rpy .*: ok; any within tolerance: 0"
    ${_data}/two_view_good.txt ${_cam} --expect-rpy 2 -3 5)
  rbslam_two_view_case(good_candidates 0 "step-3 candidates \\(grid rotations"
    ${_data}/two_view_good.txt ${_cam} --candidates)
  rbslam_two_view_case(good_c2f 0 "coarse-to-fine.*expect rpy .*: ok"
    ${_data}/two_view_good.txt ${_cam} --coarse-to-fine --expect-rpy 2 -3 5)
  # ±12°: wider than the default c2f's 2° lattice holds, so the tool takes Balanced().
  rbslam_two_view_case(good_c2f_wide 0 "coarse-to-fine, Balanced\\(\\).*expect rpy .*: ok"
    ${_data}/two_view_good.txt ${_cam} --coarse-to-fine --range-deg 12 --expect-rpy 2 -3 5)
  rbslam_two_view_case(good_gyro 0 "expect rpy .*: ok"
    ${_data}/two_view_good.txt ${_cam} --gyro 2 -3 5 --range-deg 3 --expect-rpy 2 -3 5)
  rbslam_two_view_case(good_distorted 0 "expect rpy .*: ok"
    ${_data}/two_view_distorted.txt ${_cam} --k1 -0.2 --k2 0.05 --p1 0.001 --p2 -0.001
    --expect-rpy -4 1 -6)
  # The check mode itself can fail: a wrong expected yaw gives exit 5.
  rbslam_two_view_case(wrong_check 5 "NOT MET; any within tolerance: none"
    ${_data}/two_view_good.txt ${_cam} --expect-rpy 2 -3 9)
  rbslam_two_view_case(help 0 "at-edge .*boundary of the search region" --help)
  # Bad inputs: non-zero exit and a message naming the file and line.
  rbslam_two_view_case(bad_parse 2 "two_view_bad_parse.txt:4: expected 4 numbers"
    ${_data}/two_view_bad_parse.txt ${_cam})
  rbslam_two_view_case(bad_nan 2 "two_view_bad_nan.txt:3: value 3 is not a finite number"
    ${_data}/two_view_bad_nan.txt ${_cam})
  rbslam_two_view_case(bad_trailing 2 "two_view_bad_trailing.txt:2: unexpected text"
    ${_data}/two_view_bad_trailing.txt ${_cam})
  rbslam_two_view_case(too_few 2 "two_view_too_few.txt: too few matches: 4"
    ${_data}/two_view_too_few.txt ${_cam})
  rbslam_two_view_case(too_many 2 "two_view_too_many.txt:66: too many matches"
    ${_data}/two_view_too_many.txt ${_cam})
  rbslam_two_view_case(missing_file 2 "no_such_file.txt: cannot open"
    ${_data}/no_such_file.txt ${_cam})
  rbslam_two_view_case(missing_intrinsics 1 "--fx, --fy, --cx and --cy are required"
    ${_data}/two_view_good.txt --fx 300)
  rbslam_two_view_case(bad_option 1 "--step-deg needs a finite number"
    ${_data}/two_view_good.txt ${_cam} --step-deg nan)
  rbslam_two_view_case(all_outliers 3 "no hypothesis"
    ${_data}/two_view_all_outliers.txt ${_cam})
endif()

# rbslam_tum_pairs: real TUM pairs -> ORB matches -> pose search (needs OpenCV; optional).
if(TARGET rbslam_example_opencv_five_point)
  add_executable(rbslam_tum_pairs tum_pairs_main.cc)
  target_link_libraries(rbslam_tum_pairs PRIVATE rbslam::mono rbslam_example_opencv_five_point)
  rbslam_relaxed(rbslam_tum_pairs)
  set_source_files_properties(tum_pairs_main.cc PROPERTIES COMPILE_OPTIONS "-fexceptions")
  if(RBSLAM_BUILD_TESTS)
    add_test(NAME tum_pairs COMMAND rbslam_tum_pairs)
    set_tests_properties(tum_pairs PROPERTIES SKIP_RETURN_CODE 77
                         ENVIRONMENT "RBSLAM_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data")
  endif()
endif()
