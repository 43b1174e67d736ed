#include "mono_eval/alignment.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace rbslam::mono_eval {
namespace {

Vec3d Centroid(const std::vector<Vec3d>& p) {
  Vec3d mu = Vec3d::Zero();
  for (const Vec3d& x : p) mu += x;
  return mu / static_cast<double>(p.size());
}

/// sqrt of the eigenvalues of (1/n) sum (p - mu)(p - mu)^T, decreasing [m].
Vec3d PrincipalSpread(const std::vector<Vec3d>& p, const Vec3d& mu) {
  Mat3d c = Mat3d::Zero();
  for (const Vec3d& x : p) c += (x - mu) * (x - mu).transpose();
  c /= static_cast<double>(p.size());
  const Eigen::SelfAdjointEigenSolver<Mat3d> eig(c, Eigen::EigenvaluesOnly);
  const Vec3d ev = eig.eigenvalues();  // increasing
  return Vec3d(std::sqrt(std::max(ev(2), 0.0)), std::sqrt(std::max(ev(1), 0.0)),
               std::sqrt(std::max(ev(0), 0.0)));
}

bool Collinear(const Vec3d& spread) {
  return !(spread(1) > 1e-6 * spread(0)) || !(spread(1) > 1e-12);
}

}  // namespace

Mat3d NearestRotation(const Mat3d& m) {
  const Eigen::JacobiSVD<Mat3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3d s = Mat3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2, 2) = -1.0;
  return svd.matrixU() * s * svd.matrixV().transpose();
}

Status Umeyama(const std::vector<Vec3d>& source, const std::vector<Vec3d>& target,
               bool with_scale, Sim3* target_S_source, UmeyamaInfo* info) {
  if (source.size() != target.size() || source.size() < 3) return Status::InvalidArgument();
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (!source[i].allFinite() || !target[i].allFinite()) return Status::InvalidArgument();
  }
  const double n = static_cast<double>(source.size());
  const Vec3d mu_x = Centroid(source);
  const Vec3d mu_y = Centroid(target);
  const Vec3d spread_x = PrincipalSpread(source, mu_x);
  const Vec3d spread_y = PrincipalSpread(target, mu_y);
  if (Collinear(spread_x) || Collinear(spread_y)) return Status::Degenerate();
  double sigma2_x = 0.0;
  Mat3d sigma_xy = Mat3d::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Vec3d dx = source[i] - mu_x;
    sigma2_x += dx.squaredNorm();
    sigma_xy += (target[i] - mu_y) * dx.transpose();
  }
  sigma2_x /= n;
  sigma_xy /= n;
  const Eigen::JacobiSVD<Mat3d> svd(sigma_xy, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3d d = svd.singularValues();
  if (!(d(1) > 1e-12 * d(0))) return Status::Degenerate();
  Mat3d s = Mat3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2, 2) = -1.0;
  Sim3 out;
  out.rotation = svd.matrixU() * s * svd.matrixV().transpose();
  out.scale = with_scale ? (d(0) * s(0, 0) + d(1) * s(1, 1) + d(2) * s(2, 2)) / sigma2_x : 1.0;
  if (!(out.scale > 0.0) || !std::isfinite(out.scale)) return Status::Degenerate();
  out.translation = mu_y - out.scale * (out.rotation * mu_x);
  if (info != nullptr) {
    info->singular_values = d;
    info->source_spread_m = spread_x;
    double sum2 = 0.0;
    for (std::size_t i = 0; i < source.size(); ++i) sum2 += (target[i] - out * source[i]).squaredNorm();
    info->rmse_m = std::sqrt(sum2 / n);
  }
  *target_S_source = out;
  return Status::Ok();
}

Status AlignTrajectory(const std::vector<Se3d>& gt, const std::vector<Se3d>& est,
                       const AlignOptions& options, AlignmentResult* out) {
  if (gt.size() != est.size() || gt.size() < 3) return Status::InvalidArgument();
  std::vector<Vec3d> x(est.size()), y(gt.size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    x[i] = est[i].translation();
    y[i] = gt[i].translation();
    if (!x[i].allFinite() || !y[i].allFinite()) return Status::InvalidArgument();
  }
  const bool with_scale = options.kind == AlignmentKind::kSim3;
  const Vec3d mu_x = Centroid(x);
  const Vec3d mu_y = Centroid(y);
  const Vec3d spread = PrincipalSpread(x, mu_x);
  AlignmentResult r;
  r.spread_ratio = spread(0) > 0.0 ? spread(1) / spread(0) : 0.0;
  const bool nearly_collinear = r.spread_ratio < options.min_spread_ratio;
  if (!nearly_collinear) {
    const Status s = Umeyama(x, y, with_scale, &r.gt_S_est);
    if (s.ok()) {
      r.rotation_source = RotationSource::kPositions;
      *out = r;
      return Status::Ok();
    }
    if (s != Status::Degenerate()) return s;
  }
  if (!options.orientation_fallback) return Status::Degenerate();
  // Rotation from the orientations, then scale and translation from the positions.
  Mat3d m = Mat3d::Zero();
  for (std::size_t i = 0; i < gt.size(); ++i) {
    m += gt[i].rotation().matrix() * est[i].rotation().matrix().transpose();
  }
  const Mat3d rotation = NearestRotation(m);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const Vec3d dx = rotation * (x[i] - mu_x);
    num += (y[i] - mu_y).dot(dx);
    den += dx.squaredNorm();
  }
  if (!(den > 1e-24)) return Status::Degenerate();  // all estimated positions coincide
  r.gt_S_est.rotation = rotation;
  r.gt_S_est.scale = with_scale ? num / den : 1.0;
  if (!(r.gt_S_est.scale > 0.0)) return Status::Degenerate();
  r.gt_S_est.translation = mu_y - r.gt_S_est.scale * (rotation * mu_x);
  r.rotation_source = RotationSource::kOrientations;
  *out = r;
  return Status::Ok();
}

}  // namespace rbslam::mono_eval
