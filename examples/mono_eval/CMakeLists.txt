# rbslam_mono_eval: trajectory evaluation for monocular SLAM (TUM files, timestamp association,
# Umeyama Sim(3)/SE(3) alignment, ATE with per-axis spreads, RPE) and the 3-D SVG plotter;
# rbslam_eval: the command-line tool. Hosted only; may use the standard library. The readers go
# through rbslam::port_file (LineReader, the checked number parser, the ground-truth readers).
if(RBSLAM_BARE_METAL)
  return()
endif()
if(NOT TARGET rbslam::port_file)
  message(STATUS "rbslam_mono_eval skipped: needs rbslam::port_file (zlib, libpng, libjpeg)")
  return()
endif()
set(RBSLAM_MONO_EVAL_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/trajectory_io.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/landmark_io.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/associate.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/alignment.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/metrics.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/evaluate.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/svg_plot.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/report.cc)
add_library(rbslam_mono_eval STATIC ${RBSLAM_MONO_EVAL_SOURCES})
target_include_directories(rbslam_mono_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rbslam_mono_eval PUBLIC rbslam::base rbslam::geometry rbslam::port_file)
rbslam_relaxed(rbslam_mono_eval)

if(NOT TARGET rbslam_cli)
  message(STATUS "rbslam_eval skipped: needs rbslam_cli (examples/cli, port_file)")
  return()
endif()
add_executable(rbslam_eval src/eval_main.cc)
target_link_libraries(rbslam_eval PRIVATE rbslam_mono_eval rbslam_cli)
rbslam_relaxed(rbslam_eval)

if(RBSLAM_BUILD_TESTS)
  # Each case runs the CLI through two_view's check_cli.cmake: exit code + a regex on the output.
  set(_data ${PROJECT_SOURCE_DIR}/tests/mono_eval/data)
  function(rbslam_eval_case name expect_rc regex)
    add_test(NAME eval_${name}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rbslam_eval>
                     "-DARGS=${ARGN}" -DEXPECT_RC=${expect_rc} "-DREGEX=${regex}"
                     -P ${PROJECT_SOURCE_DIR}/examples/two_view/check_cli.cmake)
  endfunction()
  # est_sim3.txt = a known similarity (s = 0.5) of gt_circle.txt: ATE 0 after Sim(3).
  rbslam_eval_case(sim3_exact 0 "scale 2\\.000000.*ATE \\[m\\]: rmse 0\\.0000"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --sim3)
  rbslam_eval_case(se3_not_exact 0 "scale 1\\.000000.*ATE \\[m\\]: rmse [1-9]"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --se3)
  rbslam_eval_case(plot 0 "plot: .*eval_plot\\.svg"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --plot ${CMAKE_CURRENT_BINARY_DIR}/eval_plot.svg
    --landmarks ${_data}/landmarks_cov.txt)
  rbslam_eval_case(errors_csv 0 "errors: .*eval_errors\\.csv"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --errors ${CMAKE_CURRENT_BINARY_DIR}/eval_errors.csv)
  rbslam_eval_case(errors_unwritable 3 "/nonexistent_dir/e\\.csv: cannot write"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --errors /nonexistent_dir/e.csv)
  rbslam_eval_case(plot_unwritable 3 "/nonexistent_dir/p\\.svg: cannot write"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --plot /nonexistent_dir/p.svg)
  rbslam_eval_case(no_fallback_line 4 "degenerate alignment"
    ${_data}/line_gt.txt ${_data}/line_gt.txt --no-fallback)
  rbslam_eval_case(fallback_line 0 "rotation from the orientations.*rmse 0\\.000000"
    ${_data}/line_gt.txt ${_data}/line_gt.txt)
  rbslam_eval_case(bad_axes 2 "--top-axes 'xx': needs two different letters"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --top-axes xx)
  rbslam_eval_case(flipped_axes 0 "plot: "
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --top-axes xz --side-axes z-y
    --plot ${CMAKE_CURRENT_BINARY_DIR}/eval_flipped.svg)
  rbslam_eval_case(bad_axes_trailing 2 "--side-axes 'x-yz': needs two different letters"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --side-axes x-yz)
  rbslam_eval_case(bad_format 2 "--gt-format 'kitti': not one of tum\\|tsukuba\\|euroc"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --gt-format kitti)
  # Real data (../shared/data): the Tsukuba ground truth against itself written as TUM.
  set(_tsukuba ${PROJECT_SOURCE_DIR}/../shared/data/tsukuba/groundtruth.txt)
  if(EXISTS ${_tsukuba})
    rbslam_eval_case(tsukuba_self 0 "150 poses.*associated 150.*ATE \\[m\\]: rmse 0\\.000000.*of the 3\\.[0-9]+ m path"
      ${_tsukuba} ${_tsukuba} --gt-format tsukuba --est-format tsukuba --se3)
  else()
    message(STATUS "rbslam_eval: ctest eval_tsukuba_self skipped (no ${_tsukuba})")
  endif()
  rbslam_eval_case(delta_seconds 0 "RPE \\(delta 0\\.5 s, "
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --delta 0.5 --delta-unit s)
  rbslam_eval_case(bad_row 3 "bad_row\\.txt:4: 7 fields, want 8"
    ${_data}/gt_circle.txt ${_data}/bad_row.txt)
  rbslam_eval_case(bad_nan 3 "bad_nan\\.txt:3: field 4 \\('nan'\\) is not finite"
    ${_data}/bad_nan.txt ${_data}/est_sim3.txt)
  rbslam_eval_case(bad_text 3 "bad_text\\.txt:2: 9 fields, want 8"
    ${_data}/gt_circle.txt ${_data}/bad_text.txt)
  rbslam_eval_case(bad_quaternion 3 "bad_quaternion\\.txt:2: quaternion norm"
    ${_data}/gt_circle.txt ${_data}/bad_quaternion.txt)
  rbslam_eval_case(bad_order 3 "bad_order\\.txt:3: timestamp -0\\.003656000 before the previous 0\\.103474000"
    ${_data}/gt_circle.txt ${_data}/bad_order.txt)
  rbslam_eval_case(missing_file 3 "no_such_file\\.txt: cannot open"
    ${_data}/gt_circle.txt ${_data}/no_such_file.txt)
  rbslam_eval_case(too_few 4 "too few associated poses: 2"
    ${_data}/gt_circle.txt ${_data}/two_poses.txt)
  rbslam_eval_case(no_overlap 4 "too few associated poses: 0"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --offset 100)
  rbslam_eval_case(one_file 2 "missing GT EST; see --help"
    ${_data}/gt_circle.txt)
  rbslam_eval_case(bad_option 2 "unknown flag '--frobnicate'; see --help"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --frobnicate)
  rbslam_eval_case(bad_max_dt 2 "--max-dt 'nan': not a finite number"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --max-dt nan)
  rbslam_eval_case(bad_delta_unit 2 "--delta-unit 'hours': not one of frames"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --delta-unit hours)
  rbslam_eval_case(bad_delta_frames 2 "--delta in frames must be an integer"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --delta 1.5)
  rbslam_eval_case(missing_value 2 "--plot needs a value"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --plot)
  rbslam_eval_case(help 0 "usage: rbslam_eval GT EST.*--max-dt X .*default 0.02.*exit codes:.*4  nothing to report" --help)
  rbslam_eval_case(max_dt_range 2 "--max-dt 1e-40: out of range \\[1e-09, 1e\\+06\\] s"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --max-dt 1e-40)
  rbslam_eval_case(three_files 2 "unexpected argument 'extra.txt' \\(at most 2 GT EST\\)"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt extra.txt)
  # A write that fails at close (the file is a link to /dev/full): exit 3, the file named, no
  # "errors: FILE" / "plot: FILE" claimed.
  set(_full ${CMAKE_CURRENT_BINARY_DIR}/full)
  add_test(NAME eval_errors_disk_full
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rbslam_eval>
                   "-DARGS=${_data}/gt_circle.txt;${_data}/est_sim3.txt;--errors;${_full}/e.csv"
                   -DFULL_LINKS=${_full}/e.csv -DEXPECT_RC=3 "-DREGEX=full/e\\.csv: cannot write"
                   "-DNOT_REGEX=errors: "
                   -P ${PROJECT_SOURCE_DIR}/examples/two_view/check_cli.cmake)
  add_test(NAME eval_plot_disk_full
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rbslam_eval>
                   "-DARGS=${_data}/gt_circle.txt;${_data}/est_sim3.txt;--plot;${_full}/p.svg"
                   -DFULL_LINKS=${_full}/p.svg -DEXPECT_RC=3 "-DREGEX=p\\.svg"
                   "-DNOT_REGEX=plot: "
                   -P ${PROJECT_SOURCE_DIR}/examples/two_view/check_cli.cmake)
  rbslam_eval_case(bad_landmarks 3 "bad_landmarks\\.txt:2: expected 3 or 12"
    ${_data}/gt_circle.txt ${_data}/est_sim3.txt --landmarks ${_data}/bad_landmarks.txt --plot
    ${CMAKE_CURRENT_BINARY_DIR}/unused.svg)
endif()
