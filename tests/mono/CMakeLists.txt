rbslam_add_test_suite(mono SOURCES
  # posesearch tests below
  pose_search_test.cc
  # twoview tests below
  synthetic_scene_test.cc
  eight_point_test.cc
  ransac_eight_point_test.cc
  DEPS rbslam::mono
  SHARDS "full_grid=*full_grid_local_maxima*" "fig3=*Fig. 3's*" "random=*random noise-free poses*" "seed=*epipolar planes*"
  STATISTICAL full_grid fig3 seed
)
