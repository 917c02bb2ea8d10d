#include "roughlabel/calibration/features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "roughlabel/core/options_check.h"
#include "roughlabel/core/parallel.h"

namespace roughlabel::calibration {

namespace {

enum class RefineOutcome {
  kRefined,
  kRefinedNewTemplate,
  kNoTemplate,
  kFarFromKlt,
  kOutside,
  kNotConverged,
  kLowCorrelation
};

// Aligns `patch` at the KLT position `point` and moves `point` to the refined position when
// the alignment counts (FeatureTrackerOptions::affine_refinement); otherwise keeps it and
// takes a new template there.
RefineOutcome RefinePosition(const cv::Mat& gray_f, const FeatureTrackerOptions& o,
                             AffinePatch* patch, cv::Point2f* point) {
  const Eigen::Vector2d klt(point->x, point->y);
  const double b = o.border_px;
  const bool aligned = patch->valid() && patch->Align(gray_f, klt);
  const Eigen::Vector2d c = aligned ? patch->center() : klt;
  const bool near = (c - klt).norm() <= o.affine_max_shift_px && c.x() >= b && c.y() >= b &&
                    c.x() <= gray_f.cols - 1 - b && c.y() <= gray_f.rows - 1 - b;
  if (aligned && near) {
    *point = cv::Point2f(static_cast<float>(c.x()), static_cast<float>(c.y()));
    if (!patch->NeedsNewTemplate()) return RefineOutcome::kRefined;
    patch->Reset(gray_f, c, o.affine);
    return RefineOutcome::kRefinedNewTemplate;
  }
  RefineOutcome why = RefineOutcome::kNoTemplate;
  if (aligned) {
    why = RefineOutcome::kFarFromKlt;
  } else if (patch->valid()) {
    switch (patch->last_failure()) {
      case AlignFailure::kOutsideImage:
        why = RefineOutcome::kOutside;
        break;
      case AlignFailure::kNotConverged:
        why = RefineOutcome::kNotConverged;
        break;
      case AlignFailure::kLowCorrelation:
      case AlignFailure::kNone:
        why = RefineOutcome::kLowCorrelation;
        break;
    }
  }
  patch->Reset(gray_f, klt, o.affine);
  return why;
}

void Count(RefineOutcome o, FeatureTrackerStats* s) {
  switch (o) {
    case RefineOutcome::kRefined:
      ++s->affine_refined;
      return;
    case RefineOutcome::kRefinedNewTemplate:
      ++s->affine_refined;
      ++s->affine_retemplated;
      return;
    case RefineOutcome::kNoTemplate:
      ++s->affine_no_template;
      break;
    case RefineOutcome::kFarFromKlt:
      ++s->affine_far_from_klt;
      break;
    case RefineOutcome::kOutside:
      ++s->affine_outside;
      break;
    case RefineOutcome::kNotConverged:
      ++s->affine_not_converged;
      break;
    case RefineOutcome::kLowCorrelation:
      ++s->affine_low_ncc;
      break;
  }
  ++s->affine_failed;
}

}  // namespace

Status FeatureTrackerOptions::Check() const {
  // Upper bounds: beyond them the tracker's images, windows and loops are driven by a typo.
  ROUGHLABEL_CHECK_FIELD(InRange(max_features, 1, 100000), "max_features", "in 1..100000",
                         max_features);
  ROUGHLABEL_CHECK_FIELD(InRange(threads, 0, kMaxThreads), "threads", "in 0..256 (0 = all cores)",
                         threads);
  ROUGHLABEL_CHECK_FIELD(quality_level > 0.0 && quality_level <= 1.0, "quality_level", "in (0, 1]",
                         quality_level);
  ROUGHLABEL_CHECK_FIELD(InRange(min_distance_px, 0.0, 10000.0), "min_distance_px",
                         "in [0, 10000] px", min_distance_px);
  ROUGHLABEL_CHECK_FIELD(InRange(block_size, 1, 255), "block_size", "in 1..255", block_size);
  ROUGHLABEL_CHECK_FIELD(InRange(border_px, 0, 10000), "border_px", "in 0..10000 px", border_px);
  ROUGHLABEL_CHECK_FIELD(InRange(window_px, 3, 255), "window_px", "in 3..255 px", window_px);
  ROUGHLABEL_CHECK_FIELD(InRange(pyramid_levels, 0, 16), "pyramid_levels", "in 0..16",
                         pyramid_levels);
  ROUGHLABEL_CHECK_FIELD(klt_max_iterations >= 1 && klt_max_iterations <= 100, "klt_max_iterations",
                         "in 1..100 (OpenCV's range)", klt_max_iterations);
  ROUGHLABEL_RETURN_IF_ERROR(
      AllInRange({{"klt_epsilon_px", klt_epsilon_px, 0, 100, "px", true},
                  {"forward_backward_px", forward_backward_px, 0, 10000, "px"}}));
  ROUGHLABEL_RETURN_IF_ERROR(InField("affine", affine.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(
      AllInRange({{"affine_max_shift_px", affine_max_shift_px, 0, 10000, "px", true},
                  {"ransac_threshold_px", ransac_threshold_px, 0, 10000, "px", true}}));
  ROUGHLABEL_CHECK_FIELD(ransac_confidence > 0.0 && ransac_confidence < 1.0, "ransac_confidence",
                         "in (0, 1)", ransac_confidence);
  ROUGHLABEL_RETURN_IF_ERROR(AllInRange({{"depth_consistency", depth_consistency, 0, 1000, ""},
                                         {"max_depth_m", max_depth_m, 0, 10000, "m", true}}));
  return Status::Ok();
}

FeatureTracker::FeatureTracker(const FeatureTrackerOptions& options) : options_(options) {}

double SampleDepth(const cv::Mat& depth, const Eigen::Vector2d& pixel, double consistency,
                   double max_depth_m) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (depth.empty() || depth.type() != CV_32FC1) return nan;
  const int u = static_cast<int>(std::lround(pixel.x()));
  const int v = static_cast<int>(std::lround(pixel.y()));
  if (u < 1 || v < 1 || u >= depth.cols - 1 || v >= depth.rows - 1) return nan;
  float lo = std::numeric_limits<float>::max(), hi = 0.0f;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const float z = depth.at<float>(v + dv, u + du);
      if (!std::isfinite(z) || z <= 0.0f) return nan;
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  }
  const double z = depth.at<float>(v, u);
  if (z > max_depth_m || hi - lo > consistency * z) return nan;
  return z;
}

void FeatureTracker::TrackPrevious(const cv::Mat& gray, const cv::Mat& gray_f,
                                   std::vector<cv::Point2f>* points, std::vector<int64_t>* ids,
                                   std::vector<AffinePatch>* patches) {
  const cv::Size win(options_.window_px, options_.window_px);
  std::vector<cv::Point2f> next, back;
  std::vector<uchar> st, st_back;
  std::vector<float> err;
  const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                              options_.klt_max_iterations, options_.klt_epsilon_px);
  cv::calcOpticalFlowPyrLK(prev_gray_, gray, prev_points_, next, st, err, win,
                           options_.pyramid_levels, stop);
  cv::calcOpticalFlowPyrLK(gray, prev_gray_, next, back, st_back, err, win, options_.pyramid_levels,
                           stop);
  std::vector<cv::Point2f> p0, p1;
  std::vector<int64_t> kept;
  std::vector<size_t> kept_index;
  const float b = static_cast<float>(options_.border_px);
  for (size_t i = 0; i < next.size(); ++i) {
    if (!st[i] || next[i].x < b || next[i].y < b || next[i].x > gray.cols - 1 - b ||
        next[i].y > gray.rows - 1 - b) {
      ++stats_.rejected_klt;
      continue;
    }
    const cv::Point2f d = back[i] - prev_points_[i];
    if (!st_back[i] || std::hypot(d.x, d.y) > options_.forward_backward_px) {
      ++stats_.rejected_forward_backward;
      continue;
    }
    p0.push_back(prev_points_[i]);
    p1.push_back(next[i]);
    kept.push_back(prev_ids_[i]);
    kept_index.push_back(i);
  }
  std::vector<uchar> inlier(p1.size(), 1);
  if (p1.size() >= 12) {
    cv::findFundamentalMat(p0, p1, cv::FM_RANSAC, options_.ransac_threshold_px,
                           options_.ransac_confidence, inlier);
    if (inlier.size() != p1.size()) inlier.assign(p1.size(), 1);  // degenerate: keep all
  }
  for (size_t i = 0; i < p1.size(); ++i) {
    if (!inlier[i]) {
      ++stats_.rejected_ransac;
      continue;
    }
    points->push_back(p1[i]);
    ids->push_back(kept[i]);
    if (options_.affine_refinement) patches->push_back(std::move(prev_patches_[kept_index[i]]));
  }
  if (options_.affine_refinement) {
    // Each feature's alignment is independent of the others: in parallel, then counted in
    // order (the same result for any thread count).
    std::vector<RefineOutcome> outcome(points->size());
    ParallelFor(points->size(), options_.threads, 8, [&](int, size_t begin, size_t end) {
      for (size_t j = begin; j < end; ++j) {
        outcome[j] = RefinePosition(gray_f, options_, &(*patches)[j], &(*points)[j]);
      }
    });
    for (RefineOutcome o : outcome) Count(o, &stats_);
  }
  stats_.tracked += static_cast<int64_t>(points->size());
}

void FeatureTracker::TopUp(const cv::Mat& gray, const cv::Mat& gray_f,
                           std::vector<cv::Point2f>* points, std::vector<int64_t>* ids,
                           std::vector<AffinePatch>* patches) {
  const int want = options_.max_features - static_cast<int>(points->size());
  if (want > options_.max_features / 5) {
    cv::Mat mask(gray.size(), CV_8UC1, cv::Scalar(0));
    const int b = options_.border_px;
    mask(cv::Rect(b, b, gray.cols - 2 * b, gray.rows - 2 * b)).setTo(255);
    for (const cv::Point2f& p : *points) {
      cv::circle(mask, p, static_cast<int>(options_.min_distance_px), cv::Scalar(0), -1);
    }
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(gray, corners, want, options_.quality_level, options_.min_distance_px,
                            mask, options_.block_size);
    for (const cv::Point2f& c : corners) {
      points->push_back(c);
      ids->push_back(next_id_++);
      if (options_.affine_refinement) {
        patches->emplace_back();
        patches->back().Reset(gray_f, Eigen::Vector2d(c.x, c.y), options_.affine);
      }
    }
    stats_.detected += static_cast<int64_t>(corners.size());
  }
}

TrackedFrame FeatureTracker::Process(const cv::Mat& image, const cv::Mat& depth, double stamp_s,
                                     int index) {
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_RGB2GRAY);
  } else {
    gray = image;
  }
  ++stats_.frames;
  cv::Mat gray_f;
  if (options_.affine_refinement) gray.convertTo(gray_f, CV_32F);
  std::vector<cv::Point2f> points;
  std::vector<int64_t> ids;
  std::vector<AffinePatch> patches;
  if (!prev_gray_.empty() && !prev_points_.empty() && prev_gray_.size() == gray.size()) {
    TrackPrevious(gray, gray_f, &points, &ids, &patches);
  }
  TopUp(gray, gray_f, &points, &ids, &patches);
  TrackedFrame frame;
  frame.index = index;
  frame.stamp_s = stamp_s;
  frame.points.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    FeaturePoint f;
    f.track_id = ids[i];
    f.pixel = Eigen::Vector2d(points[i].x, points[i].y);
    f.depth_m = SampleDepth(depth, f.pixel, options_.depth_consistency, options_.max_depth_m);
    frame.points.push_back(f);
  }
  prev_gray_ = gray.clone();
  prev_points_ = std::move(points);
  prev_ids_ = std::move(ids);
  prev_patches_ = std::move(patches);
  return frame;
}

bool RelativeCameraPose(const TrackedFrame& a, const TrackedFrame& b, const PinholeCamera& camera,
                        Eigen::Isometry3d* cam_b_from_cam_a, int* num_inliers, int min_inliers) {
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  size_t j = 0;
  // Both frames list features in increasing track-id order of creation; match by id.
  std::vector<std::pair<int64_t, size_t>> idx_b;
  idx_b.reserve(b.points.size());
  for (size_t i = 0; i < b.points.size(); ++i) idx_b.push_back({b.points[i].track_id, i});
  std::sort(idx_b.begin(), idx_b.end());
  for (const FeaturePoint& p : a.points) {
    if (!std::isfinite(p.depth_m)) continue;
    const auto it =
        std::lower_bound(idx_b.begin(), idx_b.end(), std::make_pair(p.track_id, size_t{0}));
    if (it == idx_b.end() || it->first != p.track_id) continue;
    const FeaturePoint& q = b.points[it->second];
    const double z = p.depth_m;
    object.emplace_back(static_cast<float>((p.pixel.x() - camera.cx) / camera.fx * z),
                        static_cast<float>((p.pixel.y() - camera.cy) / camera.fy * z),
                        static_cast<float>(z));
    image.emplace_back(static_cast<float>(q.pixel.x()), static_cast<float>(q.pixel.y()));
    ++j;
  }
  *num_inliers = 0;
  if (static_cast<int>(object.size()) < min_inliers) return false;
  cv::Mat K = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  if (!cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false, 100, 2.0f, 0.999,
                          inliers, cv::SOLVEPNP_ITERATIVE)) {
    return false;
  }
  *num_inliers = static_cast<int>(inliers.size());
  if (*num_inliers < min_inliers) return false;
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d Re;
  cv::cv2eigen(R, Re);
  cam_b_from_cam_a->setIdentity();
  cam_b_from_cam_a->linear() = Re;
  cam_b_from_cam_a->translation() =
      Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return true;
}

double RobotYawIncrement(const Eigen::Matrix3d& cam_b_from_cam_a,
                         const Eigen::Matrix3d& robot_from_cam) {
  const Eigen::Matrix3d M = robot_from_cam * cam_b_from_cam_a * robot_from_cam.transpose();
  return -std::atan2(M(1, 0), M(0, 0));
}

}  // namespace roughlabel::calibration
