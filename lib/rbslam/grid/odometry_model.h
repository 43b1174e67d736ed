// The odometry motion model of Thrun, Burgard & Fox, "Probabilistic Robotics" (2005), Sec. 5.4:
// an odometry increment u = (x, y, theta) in the robot frame of the previous pose is decomposed
// into rot1 = atan2(y, x), trans = |(x, y)|, rot2 = theta - rot1 (Table 5.5), each perturbed by
// zero-mean Gaussian noise with variances
//   var_rot1  = alpha1 rot1^2 + alpha2 trans^2        (rotation noise from rotation / translation)
//   var_trans = alpha3 trans^2 + alpha4 (rot1^2 + rot2^2)
//   var_rot2  = alpha1 rot2^2 + alpha2 trans^2
// plus the floors min_sigma_* (so a standing robot still diffuses a little and densities stay
// finite). Backward motion (|rot1| > pi/2) is handled by negating trans and turning rot1 by pi
// (so reversing does not look like a half-turn). Increments shorter than kMinTrans have rot1 = 0.
// Angles in rad, lengths in m.
#pragma once

#include "rbslam/base/random.h"
#include "rbslam/base/status.h"
#include "rbslam/geometry/se2.h"

namespace rbslam {

struct OdometryNoise {
  float alpha1 = 0.1f;   ///< [rad^2/rad^2] rotation noise from rotation.
  float alpha2 = 0.05f;  ///< [rad^2/m^2] rotation noise from translation.
  float alpha3 = 0.1f;   ///< [m^2/m^2] translation noise from translation.
  float alpha4 = 0.05f;  ///< [m^2/rad^2] translation noise from rotation.
  float min_sigma_trans = 0.002f;  ///< [m] floor of the translation std-dev.
  float min_sigma_rot = 0.002f;    ///< [rad] floor of the rotation std-devs.

  [[nodiscard]] Status Validate() const;
  /// The same model with every std-dev (not the floors) scaled by `std_scale` (alphas x s^2).
  [[nodiscard]] OdometryNoise Scaled(float std_scale) const {
    OdometryNoise n = *this;
    const float s2 = std_scale * std_scale;
    n.alpha1 *= s2;
    n.alpha2 *= s2;
    n.alpha3 *= s2;
    n.alpha4 *= s2;
    return n;
  }
};

/// (rot1, trans, rot2) decomposition of an increment (see file comment).
struct OdometryDecomposition {
  float rot1 = 0.0f;   ///< [rad]
  float trans = 0.0f;  ///< [m] signed (negative when driving backwards).
  float rot2 = 0.0f;   ///< [rad]
};

OdometryDecomposition DecomposeOdometry(const Se2f& increment);

/// Std-devs [rad, m, rad] of the three components for a decomposition.
void OdometrySigmas(const OdometryDecomposition& d, const OdometryNoise& noise, float* sigma_rot1,
                    float* sigma_trans, float* sigma_rot2);

/// Draws x_t ~ p(x_t | x_{t-1}, u_t) (Table 5.6, sample_motion_model_odometry).
Se2f SampleOdometry(const Se2f& world_T_prev, const Se2f& increment, const OdometryNoise& noise,
                    Pcg32& rng);

/// log p(x_t | x_{t-1}, u_t) as a density over (x, y, theta) [1/(m^2 rad)]: Table 5.5 evaluated
/// with the Jacobian |d(x, y, theta) / d(rot1, trans, rot2)| = |trans| of the hypothesis
/// (floored at 1e-3 m), so it integrates to ~1 over the pose space.
float OdometryLogDensity(const Se2f& world_T_prev, const Se2f& world_T_next,
                         const Se2f& increment, const OdometryNoise& noise);

}  // namespace rbslam
