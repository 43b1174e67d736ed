#include "rbslam/grid/scan_matcher.h"

#include <cmath>

namespace rbslam {

Status ScanMatcherParams::Validate() const {
  if (!std::isfinite(linear_step) || !std::isfinite(angular_step) ||
      !std::isfinite(min_score_fraction) || !std::isfinite(odometry_weight) ||
      odometry_weight < 0.0f || !std::isfinite(prior_step_fraction) ||
      prior_step_fraction < 0.0f || prior_step_fraction > 4.0f) {
    return Status::InvalidArgument();
  }
  if (linear_step <= 0.0f || angular_step <= 0.0f) return Status::InvalidArgument();
  if (refinements < 0 || refinements > 16 || max_evaluations < 1) return Status::InvalidArgument();
  if (min_score_fraction < 0.0f || min_score_fraction > 1.0f || min_beams < 0 ||
      beam_stride < 1 || window_cells < 0 || window_cells > 4) {
    return Status::InvalidArgument();
  }
  return Status::Ok();
}

namespace {
/// odometry_weight * 0.5 * squared Mahalanobis distance of x from the prior (0 without one).
float PriorPenalty(const Se2f& x, const PosePrior* prior, float weight) {
  if (prior == nullptr || weight <= 0.0f) return 0.0f;
  const Se2f e = Se2f::Between(prior->mean, x);
  const float qx = e.x() / prior->sigma_x;
  const float qy = e.y() / prior->sigma_y;
  const float qt = e.theta() / prior->sigma_theta;
  return weight * 0.5f * (qx * qx + qy * qy + qt * qt);
}
}  // namespace

ScanMatchResult MatchScan(const OccupancyGrid& grid, const Se2f& world_T_laser_guess,
                          Span<const BeamEndpoint> beams, const ObservationParams& observation,
                          const ScanMatcherParams& params, const PosePrior* prior) {
  ScanMatchResult result;
  // Effective stride: subsample only as far as min_beams beams remain (a scan with few hits,
  // e.g. one box face, would otherwise never make a good match).
  const int prepared = static_cast<int>(beams.size());
  const int keep = params.min_beams > 0 ? prepared / params.min_beams : params.beam_stride;
  const int stride = keep < 1 ? 1 : (keep < params.beam_stride ? keep : params.beam_stride);
  const int window = params.window_cells;
  const float w = params.odometry_weight;
  result.world_T_laser = world_T_laser_guess;
  result.score = EndpointScore(grid, world_T_laser_guess, beams, observation, stride, window);
  result.evaluations = 1;
  float objective = result.score - PriorPenalty(world_T_laser_guess, prior, w);
  float lin = params.linear_step;
  float ang = params.angular_step;
  int max_refinements = params.refinements;
  if (prior != nullptr && params.prior_step_fraction > 0.0f) {
    // Basin from the prior: start at >= prior_step_fraction sigma, halve down to (at most) the
    // same final step (at most 8 extra halvings: a 256x larger start).
    const float f = params.prior_step_fraction;
    const float want_lin = f * std::fmax(prior->sigma_x, prior->sigma_y);
    const float want_ang = f * prior->sigma_theta;
    int extra_lin = 0;
    while (extra_lin < 8 && lin < want_lin) {
      lin *= 2.0f;
      ++extra_lin;
    }
    int extra_ang = 0;
    while (extra_ang < 8 && ang < want_ang) {
      ang *= 2.0f;
      ++extra_ang;
    }
    max_refinements += extra_lin > extra_ang ? extra_lin : extra_ang;
  }
  int refinements = 0;
  // Bounded: every iteration evaluates 6 poses and either moves or halves the steps.
  while (refinements <= max_refinements &&
         result.evaluations + 6 <= params.max_evaluations) {
    const Se2f& c = result.world_T_laser;
    const Se2f candidates[6] = {
        Se2f(c.x() + lin, c.y(), c.theta()), Se2f(c.x() - lin, c.y(), c.theta()),
        Se2f(c.x(), c.y() + lin, c.theta()), Se2f(c.x(), c.y() - lin, c.theta()),
        Se2f(c.x(), c.y(), c.theta() + ang), Se2f(c.x(), c.y(), c.theta() - ang)};
    int best = -1;
    float best_objective = objective;
    float best_score = result.score;
    for (int j = 0; j < 6; ++j) {
      const float s = EndpointScore(grid, candidates[j], beams, observation, stride, window);
      const float o = s - PriorPenalty(candidates[j], prior, w);
      if (o > best_objective) {
        best_objective = o;
        best_score = s;
        best = j;
      }
    }
    result.evaluations += 6;
    if (best >= 0) {
      result.world_T_laser = candidates[best];
      result.score = best_score;
      objective = best_objective;
    } else {
      lin *= 0.5f;
      ang *= 0.5f;
      ++refinements;
    }
  }
  const auto used = static_cast<int>((beams.size() + static_cast<std::size_t>(stride) - 1) /
                                     static_cast<std::size_t>(stride));
  result.objective = objective;
  result.good = used >= params.min_beams &&
                result.score >= params.min_score_fraction * static_cast<float>(used);
  return result;
}

}  // namespace rbslam
