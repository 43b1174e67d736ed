rbslam_add_module(mono_slam SOURCES
  inverse_depth.cc
  inverse_depth.h
  landmark.h
  landmark_table.cc
  landmark_table.h
  map_refined_proposal.cc
  map_refined_proposal.h
  median.h
  mono_slam.cc
  mono_slam.h
  mono_slam_init.cc
  mono_slam_landmarks.cc
  mono_slam_params.cc
  mono_slam_params.h
  mono_slam_step.cc
  motion_proposal.cc
  motion_proposal.h
  observation_model.cc
  observation_model.h
  scale_estimation.cc
  scale_estimation.h
  triangulation.cc
  triangulation.h
  DEPS rbslam_base rbslam_geometry rbslam_mono
)
