// OpencvVo (opencv_vo.h). Built with -fexceptions: OpenCV reports errors by throwing.
#include "opencv_vo.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <unordered_map>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace rbslam::mono_opencv {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double ThreadCpuS() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Pose Compose(const Pose& a, const Pose& b) {  // a * b
  Pose r;
  r.R = a.R * b.R;
  r.t = a.R * b.t + a.t;
  return r;
}
Pose Inverse(const Pose& a) {
  Pose r;
  r.R = a.R.t();
  r.t = -(r.R * a.t);
  return r;
}
cv::Vec3d Centre(const Pose& camera_T_world) { return -(camera_T_world.R.t() * camera_T_world.t); }

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

cv::Matx34d Projection(const cv::Matx33d& K, const Pose& p) {
  cv::Matx34d Rt;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Rt(r, c) = p.R(r, c);
    Rt(r, 3) = p.t[r];
  }
  return K * Rt;
}

// Angle between the two viewing rays of x from centres c0 and c1 [deg].
double ParallaxDeg(const cv::Point3d& x, const cv::Vec3d& c0, const cv::Vec3d& c1) {
  const cv::Vec3d X(x.x, x.y, x.z);
  const cv::Vec3d a = X - c0, b = X - c1;
  const double na = cv::norm(a), nb = cv::norm(b);
  if (!(na > 0) || !(nb > 0)) return 0.0;
  const double c = std::max(-1.0, std::min(1.0, a.dot(b) / (na * nb)));
  return std::acos(c) * kRadToDeg;
}

}  // namespace

bool OpencvVo::Configure(const CameraK& camera, const VoParams& params, std::string* error) {
  auto fail = [&](const char* msg) {
    if (error != nullptr) *error = msg;
    return false;
  };
  if (!(camera.fx > 0) || !(camera.fy > 0) || camera.width < 32 || camera.height < 32 ||
      !std::isfinite(camera.cx) || !std::isfinite(camera.cy)) {
    return fail("bad camera (fx, fy > 0, image at least 32x32)");
  }
  if (params.features < 8 || params.features > 5000) return fail("features must be in 8..5000");
  if (params.klt_window < 5 || params.klt_levels < 0 || params.klt_levels > 8) {
    return fail("bad KLT window / levels");
  }
  if (!(params.pnp_threshold_px > 0) || !(params.essential_threshold_px > 0) ||
      !(params.tri_max_reproj_px > 0) || params.pnp_min_inliers < 6 ||
      params.init_min_points < 8) {
    return fail("bad thresholds");
  }
  cam_ = camera;
  p_ = params;
  K_ = cv::Matx33d(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  prev_pyramid_.clear();
  tracks_.clear();
  points_.clear();
  keyframes_.clear();
  poses_.clear();
  localised_.clear();
  is_keyframe_.clear();
  pre_init_obs_.clear();
  initialised_ = false;
  reference_frame_ = 0;
  init_frame_ = -1;
  kf_inliers_ = 0;
  lost_frames_ = 0;
  next_id_ = 0;
  return true;
}

cv::Point2d OpencvVo::Project(const Pose& p, const cv::Point3d& x, double* depth) const {
  const cv::Vec3d c = p.R * cv::Vec3d(x.x, x.y, x.z) + p.t;
  *depth = c[2];
  if (!(c[2] > 1e-9)) return {-1e9, -1e9};
  return {cam_.fx * c[0] / c[2] + cam_.cx, cam_.fy * c[1] / c[2] + cam_.cy};
}

void OpencvVo::Detect(const cv::Mat& grey, int anchor_kf) {
  const int need = p_.features - static_cast<int>(tracks_.size());
  if (need <= 0) return;
  cv::Mat mask(grey.size(), CV_8UC1, cv::Scalar(255));
  const int radius = static_cast<int>(std::lround(p_.min_distance_px));
  for (const Track& t : tracks_) {
    cv::circle(mask, cv::Point(static_cast<int>(std::lround(t.px.x)),
                               static_cast<int>(std::lround(t.px.y))),
               radius, cv::Scalar(0), -1);
  }
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(grey, corners, need, p_.quality_level, p_.min_distance_px, mask,
                          p_.block_size, false, 0.04);
  if (p_.subpixel && !corners.empty()) {
    cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.01));
  }
  for (const cv::Point2f& c : corners) {
    Track t;
    t.id = next_id_++;
    t.px = c;
    t.anchor_kf = anchor_kf;
    t.anchor_px = c;
    tracks_.push_back(t);
  }
}

void OpencvVo::TrackKlt(const cv::Mat& grey) {
  std::vector<cv::Mat> pyramid;
  const cv::Size win(p_.klt_window, p_.klt_window);
  cv::buildOpticalFlowPyramid(grey, pyramid, win, p_.klt_levels, true);
  if (!tracks_.empty() && !prev_pyramid_.empty()) {
    std::vector<cv::Point2f> prev, next, back;
    prev.reserve(tracks_.size());
    for (const Track& t : tracks_) prev.push_back(t.px);
    std::vector<std::uint8_t> status, status_back;
    std::vector<float> err;
    const cv::TermCriteria crit(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
    cv::calcOpticalFlowPyrLK(prev_pyramid_, pyramid, prev, next, status, err, win, p_.klt_levels,
                             crit);
    if (p_.fb_threshold_px > 0) {
      back = prev;  // initial guess for the backward pass
      cv::calcOpticalFlowPyrLK(pyramid, prev_pyramid_, next, back, status_back, err, win,
                               p_.klt_levels, crit, cv::OPTFLOW_USE_INITIAL_FLOW);
    }
    const float m = static_cast<float>(p_.edge_margin_px);
    const float w = static_cast<float>(cam_.width) - 1.0f - m;
    const float h = static_cast<float>(cam_.height) - 1.0f - m;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      bool ok = status[i] != 0 && next[i].x >= m && next[i].y >= m && next[i].x <= w &&
                next[i].y <= h;
      if (ok && p_.fb_threshold_px > 0) {
        const cv::Point2f d = back[i] - prev[i];
        ok = status_back[i] != 0 && std::sqrt(d.dot(d)) <= p_.fb_threshold_px;
      }
      if (!ok) continue;
      Track t = tracks_[i];
      t.px = next[i];
      tracks_[kept++] = t;
    }
    tracks_.resize(kept);
  }
  prev_pyramid_.swap(pyramid);
}

bool OpencvVo::SolvePnp(const std::vector<Observation>& obs, const Pose& guess, Pose* out,
                        int* inliers, std::vector<std::uint8_t>* inlier_mask) {
  *inliers = 0;
  if (inlier_mask != nullptr) inlier_mask->assign(obs.size(), 0);
  if (static_cast<int>(obs.size()) < p_.pnp_min_inliers) return false;
  // obs[i].id is a map point index here.
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  object.reserve(obs.size());
  image.reserve(obs.size());
  for (const Observation& o : obs) {
    object.push_back(points_[static_cast<std::size_t>(o.id)]);
    image.emplace_back(o.px.x, o.px.y);
  }
  cv::Mat rvec, tvec;
  cv::Rodrigues(guess.R, rvec);
  tvec = (cv::Mat_<double>(3, 1) << guess.t[0], guess.t[1], guess.t[2]);
  std::vector<int> idx;
  const bool ok = cv::solvePnPRansac(object, image, K_, cv::noArray(), rvec, tvec, true, 100,
                                     static_cast<float>(p_.pnp_threshold_px), 0.99, idx,
                                     cv::SOLVEPNP_ITERATIVE);
  if (!ok || static_cast<int>(idx.size()) < p_.pnp_min_inliers) return false;
  std::vector<cv::Point3d> in_obj;
  std::vector<cv::Point2d> in_img;
  for (int i : idx) {
    in_obj.push_back(object[static_cast<std::size_t>(i)]);
    in_img.push_back(image[static_cast<std::size_t>(i)]);
  }
  cv::solvePnPRefineLM(in_obj, in_img, K_, cv::noArray(), rvec, tvec);
  Pose p;
  cv::Mat Rm;
  cv::Rodrigues(rvec, Rm);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.R(r, c) = Rm.at<double>(r, c);
    p.t[r] = tvec.at<double>(r, 0);
  }
  if (!std::isfinite(p.t[0]) || !std::isfinite(p.t[1]) || !std::isfinite(p.t[2])) return false;
  int n = 0;
  for (std::size_t i = 0; i < object.size(); ++i) {
    double depth = 0;
    const cv::Point2d q = Project(p, object[i], &depth);
    const cv::Point2d d = q - image[i];
    const bool in = depth > 0 && std::sqrt(d.dot(d)) <= p_.pnp_threshold_px;
    if (in) ++n;
    if (inlier_mask != nullptr) (*inlier_mask)[i] = in ? 1 : 0;
  }
  if (n < p_.pnp_min_inliers) return false;
  *inliers = n;
  *out = p;
  return true;
}

bool OpencvVo::TryInitialise(int frame) {
  std::vector<cv::Point2d> p0, p1;
  std::vector<double> flow;
  for (const Track& t : tracks_) {
    p0.emplace_back(t.anchor_px.x, t.anchor_px.y);
    p1.emplace_back(t.px.x, t.px.y);
    const cv::Point2f d = t.px - t.anchor_px;
    flow.push_back(std::sqrt(static_cast<double>(d.dot(d))));
  }
  if (static_cast<int>(p0.size()) < p_.init_min_points) return false;
  if (Median(flow) < p_.init_min_flow_px) return false;
  cv::Mat mask;
  cv::Mat E = cv::findEssentialMat(p0, p1, K_, cv::RANSAC, 0.999, p_.essential_threshold_px,
                                   mask);
  if (E.rows < 3 || E.cols != 3) return false;
  if (E.rows > 3) E = E.rowRange(0, 3).clone();  // several solutions: the best-supported first
  cv::Mat Rm, tm;
  const int good_pose = cv::recoverPose(E, p0, p1, K_, Rm, tm, mask);
  if (good_pose < p_.init_min_points) return false;
  Pose pose;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.R(r, c) = Rm.at<double>(r, c);
    pose.t[r] = tm.at<double>(r, 0);
  }
  const double tn = cv::norm(pose.t);
  if (!(tn > 0)) return false;
  pose.t *= 1.0 / tn;  // the scale: the initial baseline is 1

  std::vector<cv::Point2d> q0, q1;
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < p0.size(); ++i) {
    if (mask.at<std::uint8_t>(static_cast<int>(i)) == 0) continue;
    q0.push_back(p0[i]);
    q1.push_back(p1[i]);
    which.push_back(i);
  }
  const Pose identity;
  cv::Mat X4;
  cv::triangulatePoints(Projection(K_, identity), Projection(K_, pose), q0, q1, X4);
  X4.convertTo(X4, CV_64F);
  const cv::Vec3d c0 = Centre(identity), c1 = Centre(pose);
  std::vector<int> status(tracks_.size(), 0);  // 0 outlier, 1 good, 2 too little parallax
  std::vector<cv::Point3d> xs(tracks_.size());
  std::vector<double> par_of(tracks_.size(), 0.0);
  std::vector<double> parallax;
  int good = 0;
  for (std::size_t k = 0; k < which.size(); ++k) {
    const double w = X4.at<double>(3, static_cast<int>(k));
    if (!(std::fabs(w) > 1e-12)) continue;
    const cv::Point3d x(X4.at<double>(0, static_cast<int>(k)) / w,
                        X4.at<double>(1, static_cast<int>(k)) / w,
                        X4.at<double>(2, static_cast<int>(k)) / w);
    double d0 = 0, d1 = 0;
    const cv::Point2d r0 = Project(identity, x, &d0) - q0[k];
    const cv::Point2d r1 = Project(pose, x, &d1) - q1[k];
    const double par = ParallaxDeg(x, c0, c1);
    const std::size_t i = which[k];
    if (par < p_.init_point_parallax_deg) {
      status[i] = 2;  // not an outlier, just too close to the baseline's direction or too far
      continue;
    }
    if (!(d0 > 0) || !(d1 > 0) || std::sqrt(r0.dot(r0)) > p_.tri_max_reproj_px ||
        std::sqrt(r1.dot(r1)) > p_.tri_max_reproj_px) {
      continue;
    }
    status[i] = 1;
    xs[i] = x;
    par_of[i] = par;
    parallax.push_back(par);
    ++good;
  }
  if (good < p_.init_min_points || Median(parallax) < p_.init_min_parallax_deg) return false;

  // Accept: two key frames, the map, the tracks.
  keyframes_.clear();
  keyframes_.push_back({reference_frame_, identity});
  keyframes_.push_back({frame, pose});
  points_.clear();
  std::vector<Track> kept;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track t = tracks_[i];
    if (status[i] == 0) continue;  // RANSAC / cheirality / reprojection outlier: dropped
    t.anchor_kf = 0;
    if (status[i] == 1) {
      t.parallax_deg = par_of[i];
      t.point = static_cast<int>(points_.size());
      points_.push_back(xs[i]);
    }
    kept.push_back(t);
  }
  tracks_.swap(kept);
  poses_[static_cast<std::size_t>(frame)] = pose;
  localised_[static_cast<std::size_t>(frame)] = 1;
  is_keyframe_[static_cast<std::size_t>(reference_frame_)] = 1;
  is_keyframe_[static_cast<std::size_t>(frame)] = 1;
  initialised_ = true;
  init_frame_ = frame;
  kf_inliers_ = good;

  // The frames between the reference and this one: PnP on what they saw of the new map.
  std::unordered_map<std::int64_t, int> point_of;
  for (const Track& t : tracks_) {
    if (t.point >= 0) point_of[t.id] = t.point;
  }
  Pose guess = identity;
  for (int f = reference_frame_ + 1; f < frame; ++f) {
    std::vector<Observation> obs;
    for (const Observation& o : pre_init_obs_[static_cast<std::size_t>(f - reference_frame_)]) {
      const auto it = point_of.find(o.id);
      if (it != point_of.end()) obs.push_back({it->second, o.px});
    }
    Pose p;
    int inliers = 0;
    if (SolvePnp(obs, guess, &p, &inliers, nullptr)) {
      poses_[static_cast<std::size_t>(f)] = p;
      localised_[static_cast<std::size_t>(f)] = 1;
      guess = p;
    }
  }
  pre_init_obs_.clear();
  return true;
}

bool OpencvVo::NeedKeyframe(const Pose& pose, int inliers) const {
  if (inliers < p_.kf_min_tracked) return true;
  if (static_cast<double>(inliers) < p_.kf_tracked_fraction * static_cast<double>(kf_inliers_)) {
    return true;
  }
  // Baseline to the last key frame relative to the median depth of the map points in view.
  std::vector<double> depth;
  for (const Track& t : tracks_) {
    if (t.point < 0) continue;
    double d = 0;
    Project(pose, points_[static_cast<std::size_t>(t.point)], &d);
    if (d > 0) depth.push_back(d);
  }
  const double median_depth = Median(depth);
  const double baseline = cv::norm(Centre(pose) - Centre(keyframes_.back().pose));
  return median_depth > 0 && baseline > p_.kf_baseline_ratio * median_depth;
}

int OpencvVo::TriangulateAtKeyframe(const Pose& pose, int* retriangulated) {
  *retriangulated = 0;
  const int current = static_cast<int>(keyframes_.size()) - 1;
  const cv::Vec3d c1 = Centre(pose);
  const cv::Matx34d P1 = Projection(K_, pose);
  std::vector<std::uint8_t> drop(tracks_.size(), 0);
  int added = 0;
  // Grouped by the key frame the track was born in.
  for (int a = 0; a < current; ++a) {
    std::vector<std::size_t> which;
    std::vector<cv::Point2d> q0, q1;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      const Track& t = tracks_[i];
      if (t.anchor_kf != a) continue;
      if (t.point >= 0 && !(p_.retriangulate_factor > 0)) continue;
      which.push_back(i);
      q0.emplace_back(t.anchor_px.x, t.anchor_px.y);
      q1.emplace_back(t.px.x, t.px.y);
    }
    if (which.empty()) continue;
    const Pose& pa = keyframes_[static_cast<std::size_t>(a)].pose;
    const cv::Vec3d c0 = Centre(pa);
    cv::Mat X4;
    cv::triangulatePoints(Projection(K_, pa), P1, q0, q1, X4);
    X4.convertTo(X4, CV_64F);
    for (std::size_t k = 0; k < which.size(); ++k) {
      const double w = X4.at<double>(3, static_cast<int>(k));
      if (!(std::fabs(w) > 1e-12)) continue;  // at infinity: wait
      const cv::Point3d x(X4.at<double>(0, static_cast<int>(k)) / w,
                          X4.at<double>(1, static_cast<int>(k)) / w,
                          X4.at<double>(2, static_cast<int>(k)) / w);
      Track& t = tracks_[which[k]];
      const double par = ParallaxDeg(x, c0, c1);
      if (par < p_.tri_min_parallax_deg) continue;  // wait for more baseline
      if (t.point >= 0 && par < p_.retriangulate_factor * t.parallax_deg) continue;
      double d0 = 0, d1 = 0;
      const cv::Point2d r0 = Project(pa, x, &d0) - q0[k];
      const cv::Point2d r1 = Project(pose, x, &d1) - q1[k];
      if (!(d0 > 0) || !(d1 > 0) || std::sqrt(r0.dot(r0)) > p_.tri_max_reproj_px ||
          std::sqrt(r1.dot(r1)) > p_.tri_max_reproj_px) {
        // Enough parallax but inconsistent: a mistrack (a map point keeps its old position).
        if (t.point < 0) drop[which[k]] = 1;
        continue;
      }
      t.parallax_deg = par;
      if (t.point >= 0) {  // the longer baseline replaces the point
        points_[static_cast<std::size_t>(t.point)] = x;
        ++*retriangulated;
        continue;
      }
      t.point = static_cast<int>(points_.size());
      points_.push_back(x);
      ++added;
    }
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (drop[i] == 0) tracks_[kept++] = tracks_[i];
  }
  tracks_.resize(kept);
  return added;
}

FrameReport OpencvVo::Process(const cv::Mat& grey) {
  FrameReport rep;
  const int frame = static_cast<int>(poses_.size());
  poses_.emplace_back();
  localised_.push_back(0);
  is_keyframe_.push_back(0);
  double c0 = ThreadCpuS();
  try {
    if (grey.type() != CV_8UC1 || grey.cols != cam_.width || grey.rows != cam_.height) {
      rep.error = "frame size or type differs from the camera's";
      return rep;
    }
    TrackKlt(grey);
    auto save_obs = [&]() {
      std::vector<Observation> obs;
      obs.reserve(tracks_.size());
      for (const Track& t : tracks_) obs.push_back({t.id, t.px});
      pre_init_obs_.push_back(std::move(obs));
    };
    if (!initialised_) {
      // A new reference frame at the start, or when too few tracks survive.
      if (frame == 0 || static_cast<int>(tracks_.size()) < p_.init_min_points) {
        tracks_.clear();
        pre_init_obs_.clear();
        Detect(grey, -1);
        // The world moves to this frame: the earlier frames (the old reference) are not localised.
        std::fill(localised_.begin(), localised_.end(), 0);
        reference_frame_ = frame;
        localised_[static_cast<std::size_t>(frame)] = 1;  // the world frame
        save_obs();
        rep.tracks = static_cast<int>(tracks_.size());
        rep.cpu_track_s = ThreadCpuS() - c0;
        rep.localised = true;
        return rep;
      }
      save_obs();
      rep.tracks = static_cast<int>(tracks_.size());
      const double c1 = ThreadCpuS();
      rep.cpu_track_s = c1 - c0;
      const bool init = TryInitialise(frame);
      const double c2 = ThreadCpuS();
      rep.cpu_pose_s = c2 - c1;
      if (init) {
        rep.initialised = rep.localised = rep.keyframe = true;
        rep.new_points = static_cast<int>(points_.size());
        rep.inliers = kf_inliers_;
        Detect(grey, 1);
        rep.cpu_track_s += ThreadCpuS() - c2;
      }
      return rep;
    }

    // Tracking: PnP against the map from the constant-velocity prediction.
    rep.tracks = static_cast<int>(tracks_.size());
    const double c1 = ThreadCpuS();
    rep.cpu_track_s = c1 - c0;
    rep.initialised = true;
    std::vector<Observation> obs;
    std::vector<std::size_t> obs_track;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      if (tracks_[i].point < 0) continue;
      obs.push_back({tracks_[i].point, tracks_[i].px});
      obs_track.push_back(i);
    }
    rep.map_tracks = static_cast<int>(obs.size());
    const std::size_t f = static_cast<std::size_t>(frame);
    Pose guess = poses_[f - 1];
    if (f >= 2 && localised_[f - 1] != 0 && localised_[f - 2] != 0) {
      guess = Compose(Compose(poses_[f - 1], Inverse(poses_[f - 2])), poses_[f - 1]);
    }
    Pose pose;
    int inliers = 0;
    std::vector<std::uint8_t> mask;
    if (SolvePnp(obs, guess, &pose, &inliers, &mask)) {
      poses_[f] = pose;
      localised_[f] = 1;
      rep.localised = true;
      rep.inliers = inliers;
      // Map tracks far from their projection are mistracks: dropped.
      std::vector<std::uint8_t> drop(tracks_.size(), 0);
      for (std::size_t k = 0; k < obs.size(); ++k) {
        if (mask[k] != 0) continue;
        double d = 0;
        const cv::Point2d q =
            Project(pose, points_[static_cast<std::size_t>(obs[k].id)], &d);
        const cv::Point2d e = q - cv::Point2d(obs[k].px.x, obs[k].px.y);
        if (!(d > 0) || std::sqrt(e.dot(e)) > p_.outlier_drop_px) drop[obs_track[k]] = 1;
      }
      std::size_t kept = 0;
      for (std::size_t i = 0; i < tracks_.size(); ++i) {
        if (drop[i] == 0) tracks_[kept++] = tracks_[i];
      }
      tracks_.resize(kept);
    } else {
      poses_[f] = guess;  // not localised: the prediction (reported as lost)
      ++lost_frames_;
    }
    if (rep.localised && NeedKeyframe(pose, inliers)) {
      keyframes_.push_back({frame, pose});
      is_keyframe_[f] = 1;
      rep.keyframe = true;
      rep.new_points = TriangulateAtKeyframe(pose, &rep.retriangulated);
      kf_inliers_ = inliers + rep.new_points;  // what the next frames should still see
      const double c2 = ThreadCpuS();
      rep.cpu_pose_s = c2 - c1;
      Detect(grey, static_cast<int>(keyframes_.size()) - 1);
      rep.cpu_track_s += ThreadCpuS() - c2;
    } else {
      rep.cpu_pose_s = ThreadCpuS() - c1;
    }
  } catch (const cv::Exception& e) {
    rep.error = e.what();
    rep.cpu_pose_s = ThreadCpuS() - c0 - rep.cpu_track_s;
  }
  return rep;
}

}  // namespace rbslam::mono_opencv
