// Filter settings for the two-box scenario (box_scenario.h), shared by rbslam_lookahead_boxes and
// rbslam_slam_demo. Header-only: include it from a target that links rbslam::grid.
#pragma once

#include <cstdint>

#include "grid_sim/box_scenario.h"
#include "rbslam/grid/grid_slam_params.h"

namespace rbslam::sim {

/// Map, motion model, ranges and matcher for the box world; the caller sets the look-ahead
/// parameters and anything else it varies. The map is 25.6 m x 12.8 m at 5 cm (16 x 8 patches of
/// 32 x 32 cells) centred between the boxes.
/// Motion model: the simulator's own alpha model (right when the odometry has no bias), or with
/// `inflated` 0.03/0.002/0.006/0.002 (3x the variances of the rotation and translation terms, 4x
/// the cross terms: room for the default odometry's scale error and heading drift); both scaled by
/// filter_noise^2 (filter_noise scales the standard deviations).
inline GridSlamParams BoxFilterParams(const BoxScenarioParams& scenario, Proposal proposal,
                                      int particles, std::uint64_t seed, bool inflated = false,
                                      double filter_noise = 1.0) {
  GridSlamParams p;
  p.proposal = proposal;
  p.particles = particles;
  p.seed = seed;
  p.map = GridGeometry::Centered(static_cast<float>(0.5 * scenario.box_distance_m), 0.0f,
                                 16 * 32 * 0.05f, 8 * 32 * 0.05f, 0.05f);
  const OdometrySimParams& od = scenario.odometry;
  const float f = static_cast<float>(filter_noise * filter_noise);
  p.motion.alpha1 = f * (inflated ? 0.03f : static_cast<float>(od.alpha1));
  p.motion.alpha2 = f * (inflated ? 0.002f : static_cast<float>(od.alpha2));
  p.motion.alpha3 = f * (inflated ? 0.006f : static_cast<float>(od.alpha3));
  p.motion.alpha4 = f * (inflated ? 0.002f : static_cast<float>(od.alpha4));
  const float range = static_cast<float>(scenario.laser.max_range_m);
  p.map_update.usable_range = range;
  p.map_update.max_free_range = range;
  p.observation.usable_range = range;
  // One box face gives only 15-30 of the 180 beams: the matcher scores every prepared beam.
  p.matcher.beam_stride = 1;
  // The simulated beams have independent Gaussian range noise and the walls are exact, so the
  // product of beam likelihoods is the right weight: no tempering (the library default 0.15 is
  // for real scans, whose beam errors are correlated). With 0.15 the paper's LP-20 succeeded in
  // 4 of the first 9 runs (36 of 90 untempered): the look-ahead weights are what select the
  // particle that went the right way round the box.
  p.weight_scale = 1.0f;
  // The matcher's acceptance as before the real-log default: a scan of this world
  // that matches less than 0.3 of its hits is a wrong pose, not new space (with 0.1 SMP-50
  // failed the first 4 runs; 14 of 30 at 0.3).
  p.matcher.min_score_fraction = 0.3f;
  // SMP starts its matcher at the odometry prediction, as when the figures of this world were
  // measured (the real-log default draws the start from the motion model).
  p.smp_start = SmpStart::kPrediction;
  return p;
}

}  // namespace rbslam::sim
