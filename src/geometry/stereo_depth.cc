#include "roughlabel/geometry/stereo_depth.h"

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "roughlabel/core/options_check.h"

namespace roughlabel::geometry {

Status StereoMatcherOptions::Check() const {
  ROUGHLABEL_CHECK_FIELD(Positive(min_range_m), "min_range_m", "> 0 m", min_range_m);
  ROUGHLABEL_CHECK_FIELD(Positive(max_range_m) && max_range_m > min_range_m, "max_range_m",
                         "> min_range_m", max_range_m);
  ROUGHLABEL_CHECK_FIELD(block_size_px >= 1 && block_size_px <= 11 && block_size_px % 2 == 1,
                         "block_size_px", "odd, in 1..11 px", block_size_px);
  ROUGHLABEL_CHECK_FIELD(uniqueness_percent >= 0 && uniqueness_percent <= 100, "uniqueness_percent",
                         "in 0..100", uniqueness_percent);
  ROUGHLABEL_CHECK_FIELD(speckle_window_px >= 0, "speckle_window_px", ">= 0", speckle_window_px);
  ROUGHLABEL_CHECK_FIELD(speckle_range_px >= 0, "speckle_range_px", ">= 0", speckle_range_px);
  ROUGHLABEL_CHECK_FIELD(disp12_max_diff_px >= 0, "disp12_max_diff_px",
                         ">= 0 (negative disables the left-right check; roughlabel keeps it)",
                         disp12_max_diff_px);
  ROUGHLABEL_CHECK_FIELD(pre_filter_cap >= 1 && pre_filter_cap <= 63, "pre_filter_cap", "in 1..63",
                         pre_filter_cap);
  ROUGHLABEL_CHECK_FIELD(p1_factor >= 0 && p2_factor > p1_factor, "p2_factor",
                         "> p1_factor >= 0 (SGBM needs P2 > P1)", p2_factor);
  ROUGHLABEL_CHECK_FIELD(mode == "sgbm" || mode == "hh" || mode == "3way", "mode",
                         "sgbm, hh or 3way", "'" + mode + "'");
  return Status::Ok();
}

StatusOr<double> BaselineFromRightProjection(const Eigen::Matrix<double, 3, 4>& P_right) {
  const double fx = P_right(0, 0);
  const double baseline_m = fx > 0.0 ? -P_right(0, 3) / fx : 0.0;
  if (!(fx > 0.0) || !std::isfinite(baseline_m) || !(baseline_m > 0.0)) {
    std::ostringstream s;
    s << "the right camera's P gives no baseline (P[0] = " << fx << ", P[3] = " << P_right(0, 3)
      << "; a rectified right camera has P[3] = -fx * B with B > 0): publish the right "
         "CameraInfo's P with the baseline, or check that left and right are not swapped";
    return Status::Error(s.str());
  }
  return baseline_m;
}

int NumDisparitiesFor(double fx_px, double baseline_m, double min_range_m) {
  const double d_max = fx_px * baseline_m / min_range_m;
  const int sixteens = static_cast<int>(std::ceil(d_max / 16.0));
  return 16 * std::max(1, sixteens);
}

float DepthFromDisparity(double disparity_px, double fx_px, double baseline_m, double min_range_m,
                         double max_range_m) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  if (!std::isfinite(disparity_px) || disparity_px <= 0.0) return kNaN;
  const double z = fx_px * baseline_m / disparity_px;
  return z >= min_range_m && z <= max_range_m ? static_cast<float>(z) : kNaN;
}

cv::Mat DepthFromFixedPointDisparity(const cv::Mat& disparity_16ths, double fx_px,
                                     double baseline_m, double min_range_m, double max_range_m) {
  CV_Assert(disparity_16ths.type() == CV_16SC1);
  cv::Mat depth(disparity_16ths.size(), CV_32FC1);
  for (int v = 0; v < depth.rows; ++v) {
    const int16_t* d = disparity_16ths.ptr<int16_t>(v);
    float* z = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) {
      z[u] = DepthFromDisparity(d[u] / 16.0, fx_px, baseline_m, min_range_m, max_range_m);
    }
  }
  return depth;
}

namespace {

cv::Mat Grey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

}  // namespace

StatusOr<cv::Mat> ComputeStereoDepth(const cv::Mat& left, const cv::Mat& right, double fx_px,
                                     double baseline_m, const StereoMatcherOptions& options) {
  ROUGHLABEL_RETURN_IF_ERROR(options.Check());
  if (left.empty() || right.empty()) return Status::Error("stereo: an empty left or right image");
  if (left.size() != right.size() || left.type() != right.type()) {
    std::ostringstream s;
    s << "stereo: the left image is " << left.cols << "x" << left.rows << " (" << left.channels()
      << " channels) and the right " << right.cols << "x" << right.rows << " (" << right.channels()
      << " channels); a stereo pair needs two images of the same size and encoding";
    return Status::Error(s.str());
  }
  if (left.depth() != CV_8U || (left.channels() != 1 && left.channels() != 3)) {
    return Status::Error("stereo: images must be 8-bit grey or RGB");
  }
  if (!(fx_px > 0.0) || !(baseline_m > 0.0)) {
    return Status::Error("stereo: fx and the baseline must be positive");
  }
  const int num_disparities = NumDisparitiesFor(fx_px, baseline_m, options.min_range_m);
  const int area = options.block_size_px * options.block_size_px;
  const int mode = options.mode == "hh"     ? cv::StereoSGBM::MODE_HH
                   : options.mode == "3way" ? cv::StereoSGBM::MODE_SGBM_3WAY
                                            : cv::StereoSGBM::MODE_SGBM;
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
      /*minDisparity=*/0, num_disparities, options.block_size_px, options.p1_factor * area,
      options.p2_factor * area, options.disp12_max_diff_px, options.pre_filter_cap,
      options.uniqueness_percent, options.speckle_window_px, options.speckle_range_px, mode);
  cv::Mat disparity;
  sgbm->compute(Grey(left), Grey(right), disparity);
  return DepthFromFixedPointDisparity(disparity, fx_px, baseline_m, options.min_range_m,
                                      options.max_range_m);
}

}  // namespace roughlabel::geometry
