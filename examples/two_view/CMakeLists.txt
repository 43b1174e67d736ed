# rbslam_two_view: the pose-search command-line tool (matches through port_file's ReadMatches);
# rbslam_two_view_synth: fixture maker.
if(RBSLAM_BARE_METAL)
  return()
endif()

if(NOT TARGET rbslam_cli)
  message(STATUS "rbslam_two_view skipped: needs rbslam_cli (examples/cli, port_file)")
  return()
endif()
add_executable(rbslam_two_view two_view_main.cc)
target_link_libraries(rbslam_two_view PRIVATE rbslam::mono rbslam_cli)
rbslam_relaxed(rbslam_two_view)

add_executable(rbslam_two_view_synth make_synthetic_matches.cc)
target_include_directories(rbslam_two_view_synth PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(rbslam_two_view_synth PRIVATE rbslam::mono rbslam_cli)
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
  # Exit codes: 0 ok, 2 bad flag, 3 bad MATCHES file, 4 no hypothesis, 5 --expect-rpy not met,
  # 6 warnings with --strict (examples/cli/include/cli/exit_codes.h).
  # The check mode itself can fail: a wrong expected yaw gives exit 5.
  rbslam_two_view_case(wrong_check 5 "NOT MET; any within tolerance: none"
    ${_data}/two_view_good.txt ${_cam} --expect-rpy 2 -3 9)
  # Check mode also ranks every kept hypothesis and the step-3 candidates against the tolerance.
  rbslam_two_view_case(check_ranks 0
    "refined hypotheses \\(by cost\\) within tolerance [^\n]*: 0[^\n]*closest: rank 0.*step-3 candidates \\(by score\\) within tolerance [^\n]*: 0"
    ${_data}/two_view_good.txt ${_cam} --expect-rpy 2 -3 5)
  rbslam_two_view_case(wrong_check_ranks 5
    "refined hypotheses \\(by cost\\) within tolerance [^\n]*: none; closest: rank [0-9]+, [0-9.]+ deg"
    ${_data}/two_view_good.txt ${_cam} --expect-rpy 2 -3 9)
  rbslam_two_view_case(help 0 "at-edge .*boundary of the search region" --help)
  # Bad inputs: non-zero exit and a message naming the file and line.
  rbslam_two_view_case(bad_parse 3 "two_view_bad_parse.txt:4: x2 'abc' is not a number"
    ${_data}/two_view_bad_parse.txt ${_cam})
  rbslam_two_view_case(bad_nan 3 "two_view_bad_nan.txt:3: x2 'nan' is not finite"
    ${_data}/two_view_bad_nan.txt ${_cam})
  rbslam_two_view_case(bad_trailing 3 "two_view_bad_trailing.txt:2: unexpected text"
    ${_data}/two_view_bad_trailing.txt ${_cam})
  rbslam_two_view_case(too_few 3 "two_view_too_few.txt: too few matches: 4"
    ${_data}/two_view_too_few.txt ${_cam})
  rbslam_two_view_case(too_many 3 "two_view_too_many.txt:66: too many matches"
    ${_data}/two_view_too_many.txt ${_cam})
  rbslam_two_view_case(missing_file 3 "no_such_file.txt: cannot open"
    ${_data}/no_such_file.txt ${_cam})
  rbslam_two_view_case(missing_intrinsics 2 "--fx, --fy, --cx and --cy are required"
    ${_data}/two_view_good.txt --fx 300)
  rbslam_two_view_case(bad_option 2 "--step-deg 'nan': not a finite number"
    ${_data}/two_view_good.txt ${_cam} --step-deg nan)
  # Flags and values out of range: the flag, the value and the range.
  rbslam_two_view_case(cx_huge 2 "--cx 2e9: out of range \\[0, 100000\\] px"
    ${_data}/two_view_good.txt --fx 300 --fy 300 --cx 2e9 --cy 119.5)
  rbslam_two_view_case(gyro_huge 2 "--gyro value 2 1e30: out of range \\[-180, 180\\] deg"
    ${_data}/two_view_good.txt ${_cam} --gyro 0 1e30 0)
  rbslam_two_view_case(tiny_step 2 "--step-deg 1e-9: out of range \\[0.01, 30\\] deg"
    ${_data}/two_view_good.txt ${_cam} --step-deg 1e-9)
  rbslam_two_view_case(tiny_flag 2 "--k1 1e-40: out of range"
    ${_data}/two_view_good.txt ${_cam} --k1 1e-40)
  rbslam_two_view_case(unknown_flag 2 "unknown flag '--foo'; see --help"
    ${_data}/two_view_good.txt ${_cam} --foo)
  rbslam_two_view_case(help_exit_codes 0 "exit codes:.*4  nothing to report.*6  --strict" --help)
  # Matches files written here: a coordinate of 1e38, a tiny 1e-40, one far outside the image,
  # and ten matches without motion (x2 = x1).
  set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
  file(MAKE_DIRECTORY ${_gen})
  set(_rows "10 20 11 21\n200 30 201 31\n40 200 41 201\n150 120 151 121\n300 220 301 221\n")
  file(WRITE ${_gen}/huge.txt "${_rows}60 70 1e38 80\n")
  file(WRITE ${_gen}/tiny.txt "${_rows}60 70 1e-40 80\n")
  file(WRITE ${_gen}/far.txt "${_rows}60 70 1e8 80\n")
  # No motion: identical pixels (exit 4, said so); a camera standing still with 0.3 px of
  # tracking noise: a degenerate hypothesis, a warning on stderr, exit 6 under --strict.
  set(_still "")
  set(_jitter "")
  foreach(row "12 30 11.84 30.03" "250 40 249.92 40.06" "40 210 40.08 209.74" "160 100 160.12 99.8"
              "290 200 290.15 200.27" "80 150 79.81 149.93" "220 160 220.2 159.72" "130 30 129.77 30.23"
              "20 100 20.17 99.88" "300 120 299.86 120.08" "60 60 60.29 59.9" "200 220 199.76 220.2"
              "110 190 110.04 189.71" "270 80 269.83 80.16")
    string(REGEX MATCH "^[0-9]+ [0-9]+" _xy "${row}")
    set(_still "${_still}${_xy} ${_xy}\n")
    set(_jitter "${_jitter}${row}\n")
  endforeach()
  file(WRITE ${_gen}/still.txt "${_still}")
  file(WRITE ${_gen}/jitter.txt "${_jitter}")
  rbslam_two_view_case(huge_coordinate 3 "huge.txt:6: x2 '1e38' is out of range \\[-320, 640\\] px.*the image is 320 x 240 px"
    ${_gen}/huge.txt ${_cam})
  rbslam_two_view_case(tiny_coordinate 3 "tiny.txt:6: x2 '1e-40' is too tiny for a float"
    ${_gen}/tiny.txt ${_cam})
  rbslam_two_view_case(far_outside 3 "far.txt:6: x2 '1e8' is out of range \\[-320, 640\\] px"
    ${_gen}/far.txt ${_cam})
  # A NUL byte ends the read with file:line (/dev/zero ends at once).
  rbslam_two_view_case(dev_zero 3 "/dev/zero:1: .*NUL" /dev/zero ${_cam})
  rbslam_two_view_case(zero_motion 4 "still.txt: all 14 matches have zero displacement.*no motion"
    ${_gen}/still.txt ${_cam})
  rbslam_two_view_case(standing_still 0 "warning: .*jitter.txt: the best hypothesis is degenerate"
    ${_gen}/jitter.txt ${_cam})
  rbslam_two_view_case(standing_still_strict 6 "degenerate.*with --strict: exit 6"
    ${_gen}/jitter.txt ${_cam} --strict)
  rbslam_two_view_case(all_outliers 4 "no hypothesis"
    ${_data}/two_view_all_outliers.txt ${_cam})
endif()

# rbslam_tum_pairs: real TUM pairs -> ORB matches -> pose search (needs OpenCV; optional).
if(TARGET rbslam_example_opencv_five_point)
  add_executable(rbslam_tum_pairs tum_pairs_main.cc)
  target_link_libraries(rbslam_tum_pairs PRIVATE rbslam::mono rbslam_example_opencv_five_point rbslam_cli)
  rbslam_relaxed(rbslam_tum_pairs)
  set_source_files_properties(tum_pairs_main.cc PROPERTIES COMPILE_OPTIONS "-fexceptions")
  if(RBSLAM_BUILD_TESTS)
    add_test(NAME tum_pairs COMMAND rbslam_tum_pairs)
    set_tests_properties(tum_pairs PROPERTIES SKIP_RETURN_CODE 77
                         ENVIRONMENT "RBSLAM_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data")
  endif()
endif()
