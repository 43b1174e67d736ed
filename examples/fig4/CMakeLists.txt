# rbslam_fig4: reproduces Fig. 4 of Tomono (ICRA 2007): the monocular RBPF SLAM on the
# simulated circle and straight line, several filter variants (rows) over many seeds, per-axis
# pose-error spreads after a Sim(3) alignment, failure counts, SVG plots. Hosted only.
if(RBSLAM_BARE_METAL)
  return()
endif()

add_executable(rbslam_fig4 fig4_main.cc)
target_link_libraries(rbslam_fig4 PRIVATE rbslam::mono_slam rbslam::mono rbslam_mono_sim
                      rbslam_mono_eval)
rbslam_relaxed(rbslam_fig4)

if(RBSLAM_BUILD_TESTS)
  # One seed, few frames, every default row: exits 0 and writes its CSV (< 10 s).
  add_test(NAME fig4_smoke
           COMMAND rbslam_fig4 --seeds 1 --frames 12 --out ${CMAKE_CURRENT_BINARY_DIR}/fig4_smoke)
  set_tests_properties(fig4_smoke PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*fig4_runs\\.csv"
                       TIMEOUT 60)
endif()
