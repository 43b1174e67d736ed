// Built with -fexceptions (OpenCV reports errors by throwing cv::Exception).
#include "opencv_five_point.h"

#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace rbslam::examples {

bool OpenCvFivePoint(const Vec2f* pixel1, const Vec2f* pixel2, std::size_t n, double fx,
                     double fy, double cx, double cy, const FivePointOptions& options,
                     So3f* camera1_R_camera2, Vec3f* camera1_t_camera2, std::size_t* inliers) {
  if (n < 5) return false;
  try {
    std::vector<cv::Point2d> p1(n);
    std::vector<cv::Point2d> p2(n);
    for (std::size_t i = 0; i < n; ++i) {
      p1[i] = cv::Point2d(pixel1[i].x(), pixel1[i].y());
      p2[i] = cv::Point2d(pixel2[i].x(), pixel2[i].y());
    }
    const cv::Mat k = (cv::Mat_<double>(3, 3) << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0);
    cv::Mat mask;
    // OpenCV: p2ᵀ E p1 = 0 and X2 = R_cv X1 + t_cv, so with image 1 as OpenCV's first view,
    // rbslam's camera1_R_camera2 = R_cvᵀ and camera1_t_camera2 = -R_cvᵀ t_cv.
#if CV_VERSION_MAJOR > 4 || (CV_VERSION_MAJOR == 4 && CV_VERSION_MINOR >= 5)
    const int method = options.magsac ? cv::USAC_MAGSAC : cv::RANSAC;
#else
    if (options.magsac) return false;
    const int method = cv::RANSAC;
#endif
    const cv::Mat e = cv::findEssentialMat(p1, p2, k, method, options.probability,
                                           options.threshold_px, mask);
    if (e.rows != 3 || e.cols != 3) return false;  // several solutions stacked, or none
    cv::Mat r_cv;
    cv::Mat t_cv;
    const int kept = cv::recoverPose(e, p1, p2, k, r_cv, t_cv, mask);
    if (kept <= 0) return false;
    Mat3d r;
    Vec3d t;
    for (int i = 0; i < 3; ++i) {
      t(i) = t_cv.at<double>(i, 0);
      for (int j = 0; j < 3; ++j) r(i, j) = r_cv.at<double>(i, j);
    }
    const Mat3d rt = r.transpose();
    *camera1_R_camera2 = So3d::FromMatrix(rt).cast<float>();
    *camera1_t_camera2 = (-(rt * t)).normalized().cast<float>();
    if (inliers != nullptr) *inliers = static_cast<std::size_t>(kept);
    return true;
  } catch (const cv::Exception&) {
    return false;
  }
}

const char* OpenCvVersion() { return CV_VERSION; }

bool OpenCvHasMagsac() {
#if CV_VERSION_MAJOR > 4 || (CV_VERSION_MAJOR == 4 && CV_VERSION_MINOR >= 5)
  return true;
#else
  return false;
#endif
}

}  // namespace rbslam::examples
