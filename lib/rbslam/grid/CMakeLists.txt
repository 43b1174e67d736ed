rbslam_add_module(grid SOURCES
  grid_slam.cc
  grid_slam.h
  grid_slam_params.cc
  grid_slam_params.h
  internal/grid_localisation_model.h
  internal/look_ahead_impl.h
  internal/trace_cells_impl.h
  laser_scan.cc
  laser_scan.h
  look_ahead.h
  observation_model.cc
  observation_model.h
  occupancy_grid.cc
  occupancy_grid.h
  odometry_model.cc
  odometry_model.h
  patch_pool.h
  proposal_gaussians.cc
  proposal_gaussians.h
  scan_integration.cc
  scan_integration.h
  scan_matcher.cc
  scan_matcher.h
  trajectory_pool.h
  DEPS rbslam_base rbslam_geometry
)
