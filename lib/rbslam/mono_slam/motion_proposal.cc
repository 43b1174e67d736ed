#include "rbslam/mono_slam/motion_proposal.h"

#include "rbslam/geometry/cholesky.h"
#include "rbslam/mono/hypothesis_refinement.h"

namespace rbslam::mono_slam {

bool SampleRelativeMotion(const mono::MotionHypothesis& hypothesis, float inflation, Pcg32& rng,
                          So3f* camera1_R_camera2, Vec3f* camera1_t_camera2) {
  *camera1_R_camera2 = hypothesis.camera1_R_camera2;
  *camera1_t_camera2 = hypothesis.camera1_t_camera2;
  const bool degenerate = hypothesis.Has(mono::kHypothesisDegenerate) ||
                          !(hypothesis.camera1_t_camera2.squaredNorm() > 0.25f);
  if (degenerate) {
    Cholesky<float, 3> chol;
    if (!chol.Compute(hypothesis.covariance.topLeftCorner<3, 3>())) return false;
    const Vec3f n(rng.Normal(), rng.Normal(), rng.Normal());
    const Vec3f d_theta = inflation * (chol.L() * n);
    *camera1_R_camera2 = hypothesis.camera1_R_camera2 * So3f::Exp(d_theta);
    return true;
  }
  Cholesky<float, 5> chol;
  if (!chol.Compute(hypothesis.covariance)) return false;
  Eigen::Matrix<float, 5, 1> n;
  for (int k = 0; k < 5; ++k) n(k) = rng.Normal();
  const Eigen::Matrix<float, 5, 1> d = inflation * (chol.L() * n);
  const Eigen::Matrix<float, 3, 2> B = mono::TangentBasis(hypothesis.camera1_t_camera2);
  *camera1_R_camera2 = hypothesis.camera1_R_camera2 * So3f::Exp(d.head<3>());
  *camera1_t_camera2 = (hypothesis.camera1_t_camera2 + B * d.tail<2>()).normalized();
  return true;
}

Mat6f RelativePoseCovariance(const mono::MotionHypothesis& hypothesis, float scale,
                             float scale_variance) {
  // Inputs u = [dθ (3), dτ (2), ds (1)] with covariance blockdiag(Σ_5, σ_s²).
  Mat6f sigma_in = Mat6f::Zero();
  sigma_in.topLeftCorner<5, 5>() = hypothesis.covariance;
  sigma_in(5, 5) = scale_variance;
  const Mat3f Rt = hypothesis.camera1_R_camera2.Inverse().matrix();
  const Vec3f& t = hypothesis.camera1_t_camera2;
  Mat6f J = Mat6f::Zero();
  if (t.squaredNorm() > 0.25f) {
    const Eigen::Matrix<float, 3, 2> B = mono::TangentBasis(t);
    J.block<3, 2>(0, 3) = scale * (Rt * B);
    J.block<3, 1>(0, 5) = Rt * t;
  }
  J.block<3, 3>(3, 0) = Mat3f::Identity();
  return J * sigma_in * J.transpose();
}

}  // namespace rbslam::mono_slam
