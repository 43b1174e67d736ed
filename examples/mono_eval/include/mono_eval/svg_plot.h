// SvgPlot3d: an SVG picture of a 3-D SLAM result in two orthographic views side by side, a top
// view (world x-y by default: z up) and a side view (x-z), on one metric scale with equal
// aspect (1 m is the same length on both axes and in both panels), with ticks and grid in
// metres, a legend and caption lines. Draws trajectories (polylines, start marked by a circle),
// landmarks (dots) and, optionally, each landmark's 3x3 covariance as the k-sigma ellipse
// (k = 2 by default) of its 2x2 block in the view's axes: {p : p^T C2^-1 p = k^2}, i.e. the
// marginal in that view's plane (for k = 2 it holds 86 % of a 2-D Gaussian).
//
// Not port_file::SvgWriter: that one draws a single 2-D panel over an occupancy-map frame.
// Hosted (std::vector, std::string); streams to the file.
#pragma once

#include <string>
#include <vector>

#include "rbslam/base/status.h"
#include "rbslam/geometry/types.h"

namespace rbslam::mono_eval {

struct PlotPath {
  std::vector<Vec3d> positions;      ///< [m, world]
  std::string label;                 ///< legend text ("" = not in the legend)
  std::string color = "#1f77b4";     ///< SVG colour
  double width_px = 1.5;             ///< stroke width [px]
  bool dashed = false;               ///< dashed stroke
};

struct PlotPoints {
  std::vector<Vec3d> positions;      ///< [m, world]
  /// Empty, or one 3x3 covariance per position [m^2] (non-finite or non-PSD blocks skipped).
  std::vector<Mat3d> covariances;
  std::string label;                 ///< legend text
  std::string color = "#444444";     ///< SVG colour
  double radius_px = 2.0;            ///< dot radius [px]
};

struct PlotOptions {
  std::string title;                 ///< first line at the top ("" = none)
  int top_axes[2] = {0, 1};          ///< world axes (0 x, 1 y, 2 z) of the top view: right, up
  int side_axes[2] = {0, 2};         ///< world axes of the side view: right, up
  /// Draw -axis instead of +axis (e.g. a world in camera axes, y down: top view x, z and side
  /// view z, -y).
  bool top_flip[2] = {false, false};
  bool side_flip[2] = {false, false};
  const char* top_name = "top view";    ///< panel titles
  const char* side_name = "side view";
  double max_panel_px = 440.0;       ///< largest panel width or height [px]
  double sigma = 2.0;                ///< ellipse size k (k-sigma) [-]
  bool draw_ellipses = true;         ///< draw the covariance ellipses when given

  /// The views for a world in camera axes (x right, y down, z forward): top view x–z, side
  /// view z–(−y).
  void UseCameraAxes() {
    top_axes[0] = 0;
    top_axes[1] = 2;
    side_axes[0] = 2;
    side_axes[1] = 1;
    side_flip[1] = true;
    top_name = "top view";
    side_name = "side view";
  }
};

struct Plot {
  std::vector<PlotPath> paths;       ///< drawn first to last
  std::vector<PlotPoints> points;    ///< drawn after the paths
  std::vector<std::string> captions; ///< text lines under the legend (e.g. the ATE)
};

/// Writes the SVG. InvalidArgument: axes out of [0, 2] or equal within a view, sizes not > 0,
/// covariances given but not one per point, nothing to draw. Unavailable: cannot write
/// (*error says which).
Status WriteSvgPlot(const char* path, const Plot& plot, const PlotOptions& options,
                    std::string* error);

}  // namespace rbslam::mono_eval
