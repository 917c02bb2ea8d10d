#include "roughlabel/pipeline/calibrate_session.h"

#include <chrono>
#include <iomanip>
#include <opencv2/core.hpp>
#include <sstream>
#include <utility>

#include "frame_rectification.h"
#include "roughlabel/calibration/propagation.h"
#include "roughlabel/calibration/session_front_end.h"
#include "roughlabel/core/options_check.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/calibration_verdict.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/output_dir.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/io/session_inputs.h"
#include "stereo_frames.h"

namespace roughlabel::pipeline {
namespace {

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string DirOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

// The front end's options as this session's solver needs them.
calibration::FrontEndOptions FrontEndOptionsFor(const CalibrateSessionOptions& o) {
  calibration::FrontEndOptions f = o.front_end;
  f.fit_ground_planes = o.solver.use_ground_plane;
  // Only the gyro rotation factors (body-tilt model) weigh by the gyro's white noise.
  f.use_measured_gyro_noise = o.front_end.use_measured_gyro_noise &&
                              o.solver.gyro_rotation_factor && o.solver.estimate_body_tilt;
  return f;
}

// The summary with the output paths (defaults next to --out).
CalibrateSessionSummary SummaryWithPaths(const CalibrateSessionOptions& o) {
  CalibrateSessionSummary s;
  s.bag_path = o.bag_path;
  s.rig_path = o.rig_path;
  s.out_path = o.out_path;
  s.trajectory_path =
      o.trajectory_out_path.empty() ? DirOf(o.out_path) + "/trajectory.csv" : o.trajectory_out_path;
  const std::string prefix =
      o.report_out_prefix.empty() ? DirOf(o.out_path) + "/calibration_report" : o.report_out_prefix;
  s.report_txt_path = prefix + ".txt";
  s.report_json_path = prefix + ".json";
  s.keyframes_path = prefix + "_keyframes.csv";
  return s;
}

// No output is an input, every output's folder is writable: checked before any work.
Status CheckOutputPaths(const CalibrateSessionOptions& o, const CalibrateSessionSummary& s) {
  const std::vector<io::NamedPath> inputs = {{"`bag_path`", o.bag_path},
                                             {"`rig_path`", o.rig_path}};
  for (const std::string& path :
       {s.out_path, s.trajectory_path, s.report_txt_path, s.report_json_path, s.keyframes_path}) {
    const std::string flag = path == s.out_path          ? "`out_path`"
                             : path == s.trajectory_path ? "`trajectory_out_path`"
                                                         : "report";
    ROUGHLABEL_RETURN_IF_ERROR(io::CheckOutputFileIsNotInput({flag, path}, inputs));
    ROUGHLABEL_RETURN_IF_ERROR(io::CheckWritableFile(path, flag));
  }
  return Status::Ok();
}

// The nominal rig with the topic overrides.
StatusOr<Rig> LoadNominalRig(const CalibrateSessionOptions& o) {
  auto rig_or = io::LoadRig(o.rig_path);
  if (!rig_or.ok()) return rig_or.status().WithContext("--rig " + o.rig_path);
  Rig rig = *rig_or;
  io::ApplyTopicOverrides(o.topics_override, &rig.topics);
  return rig;
}

// Diagnostics: the image yaw increments against the gyro's at the rig's time offset.
std::string ImageYawCsv(const std::vector<calibration::ImageYawIncrement>& yaw,
                        const calibration::DeadReckoningTable& dr, double time_offset_s) {
  std::ostringstream csv;
  csv << std::setprecision(9) << "t0,t1,image_dyaw,gyro_dyaw\n";
  for (const auto& y : yaw) {
    csv << y.t0_s << "," << y.t1_s << "," << y.dyaw_rad << ","
        << dr.PoseAt(y.t1_s + time_offset_s).theta_rad - dr.PoseAt(y.t0_s + time_offset_s).theta_rad
        << "\n";
  }
  return csv.str();
}

// Drops the non-finite samples (counted in the report) and refuses broken streams, stamp
// jumps and an IMU whose gravity the rig does not put on robot +z, as `label` does.
Status CheckStreams(const CalibrateSessionOptions& o, const Rig& rig,
                    calibration::SessionInputs* in, CalibrateSessionSummary* s) {
  s->imu_health = trajectory::DropNonFiniteImu(&in->imu);
  s->odom_health = trajectory::DropNonFiniteSpeed(&in->speed);
  ROUGHLABEL_RETURN_IF_ERROR(trajectory::CheckStreamHealth(
      s->imu_health, "IMU topic " + rig.topics.imu + " in " + o.bag_path, true, o.streams));
  ROUGHLABEL_RETURN_IF_ERROR(trajectory::CheckStreamHealth(
      s->odom_health, "odometry topic " + rig.topics.odom + " in " + o.bag_path, true, o.streams));
  s->imu_gravity = imu::MeasureGravityDirection(in->imu, rig.imu_from_robot.linear().transpose());
  return imu::CheckImuMounting(
      s->imu_gravity,
      "IMU topic " + rig.topics.imu + " in " + o.bag_path + " with rig " + o.rig_path,
      o.imu_mounting);
}

// Reads the sensors, feeds every image to the front end and builds the problem (stamps
// relative to *t_base_s). The front end, with its tracked frames, is gone before the solve.
StatusOr<calibration::CalibrationProblem> RunFrontEnd(const CalibrateSessionOptions& o,
                                                      const Rig& rig, const io::BagReader& bag,
                                                      CalibrateSessionSummary* s,
                                                      double* t_base_s) {
  const auto in_bag = [&](const Status& status) { return status.WithContext(o.bag_path); };
  calibration::SessionInputs in;
  ROUGHLABEL_ASSIGN_OR_RETURN(in.imu, bag.ReadImu(rig.topics.imu));
  ROUGHLABEL_ASSIGN_OR_RETURN(in.speed, bag.ReadSpeed(rig.topics.odom));
  ROUGHLABEL_RETURN_IF_ERROR(CheckStreams(o, rig, &in, s));
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto info, bag.ReadCameraInfo(rig.topics.camera_info));
  in.rig = rig;
  if (const Status st = calibration::CheckSensorStreams(in); !st.ok()) return in_bag(st);
  ROUGHLABEL_ASSIGN_OR_RETURN(const io::ResolvedCamera camera,
                              io::ResolveCamera(info, rig, o.bag_path));
  in.camera = camera.camera;
  ROUGHLABEL_ASSIGN_OR_RETURN(const Rectifier rectifier,
                              RectifierFor(info, rig, camera, rig.topics.camera_info, o.bag_path));
  auto created = calibration::SessionFrontEnd::Create(std::move(in), FrontEndOptionsFor(o));
  if (!created.ok()) return in_bag(created.status());
  calibration::SessionFrontEnd& front_end = *created;

  const auto t_front = std::chrono::steady_clock::now();
  cv::setRNGSeed(1);  // OpenCV's RANSAC draws from theRNG(): same inputs, same tracks
  // A rig naming a right image and no depth topic: the front end's depth from the stereo pair
  // (issue 18, stereo_frames.h).
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::optional<StereoSource> stereo,
                              StereoSourceFor(bag, rig, camera, rectifier, o.stereo, o.bag_path));
  const Status visit = ForEachFrameWithDepth(
      bag, rig.topics.image, rig.topics.depth, stereo, rectifier,
      [&](const io::ImageFrame& image, const io::ImageFrame* depth) -> Status {
        front_end.FeedFrame(image.image, depth != nullptr ? depth->image : cv::Mat(), image.stamp_s,
                            image.index);
        return Status::Ok();
      });
  if (!visit.ok()) return in_bag(visit);
  if (const Status st = front_end.EndFrames(); !st.ok()) return in_bag(st);
  if (!o.debug_yaw_csv_path.empty()) {
    ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(
        o.debug_yaw_csv_path,
        ImageYawCsv(front_end.image_yaw(), front_end.dead_reckoning(), rig.time_offset_s)));
  }
  s->front_end_time_s = Since(t_front);
  auto problem = front_end.BuildProblem();
  if (!problem.ok()) return in_bag(problem.status());
  s->front_end = front_end.summary();
  *t_base_s = front_end.t_base_s();
  return problem;
}

// Everything is formatted first, then each file is written atomically.
Status WriteOutputs(const std::vector<calibration::MotionSample>& motion, double t_base_s,
                    std::chrono::steady_clock::time_point t_start, CalibrateSessionSummary* s) {
  for (const std::string& path : {s->out_path, s->trajectory_path, s->report_txt_path}) {
    ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(DirOf(path)));
  }
  std::vector<calibration::MotionSample> motion_abs = motion;
  for (auto& m : motion_abs) m.t_s += t_base_s;
  const Path trajectory = calibration::CorrectedTrajectory(
      motion_abs, s->result.keyframe_poses, s->result.speed_scale, s->result.gyro_bias_radps);
  s->trajectory_samples = static_cast<int>(trajectory.size());
  s->total_time_s = Since(t_start);
  const bool usable = s->verdict == io::kCalibrationUsable;
  if (usable) ROUGHLABEL_RETURN_IF_ERROR(io::WriteTrajectoryCsv(s->trajectory_path, trajectory));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(s->report_txt_path, FormatCalibrationReport(*s)));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(s->report_json_path, CalibrationReportJson(*s)));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(s->keyframes_path, KeyframeStatesCsv(s->result)));
  if (!usable) {
    return Status::Error(
        "the calibration of " + s->bag_path + " is not usable (" + s->verdict + "); " +
        s->out_path + " was not written" +
        (io::FileExists(s->out_path) ? " (the one there is an earlier run's)" : "") +
        ", the report is " + s->report_txt_path);
  }
  ROUGHLABEL_RETURN_IF_ERROR(io::SaveRig(s->calibrated_rig, s->out_path, CalibrationExtraYaml(*s)));
  return Status::Ok();
}

}  // namespace

Status CalibrateSessionOptions::Check() const {
  if (bag_path.empty()) return Status::Error("`bag_path` is required");
  if (rig_path.empty()) return Status::Error("`rig_path` is required (the nominal rig YAML)");
  if (out_path.empty()) return Status::Error("`out_path` is required (the calibration YAML)");
  ROUGHLABEL_RETURN_IF_ERROR(InField("front_end", front_end.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("streams", streams.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("imu_mounting", imu_mounting.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("verdict", verdict.Check()));
  return InField("solver", solver.Check());
}

StatusOr<CalibrateSessionSummary> CalibrateSession(const CalibrateSessionOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  ROUGHLABEL_RETURN_IF_ERROR(o.Check());
  CalibrateSessionSummary s = SummaryWithPaths(o);
  ROUGHLABEL_RETURN_IF_ERROR(CheckOutputPaths(o, s));
  ROUGHLABEL_ASSIGN_OR_RETURN(const Rig rig, LoadNominalRig(o));
  s.initial_rig = rig;
  ROUGHLABEL_ASSIGN_OR_RETURN(auto bag, io::BagReader::Open(o.bag_path));
  double t_base_s = 0.0;
  ROUGHLABEL_ASSIGN_OR_RETURN(const calibration::CalibrationProblem problem,
                              RunFrontEnd(o, rig, *bag, &s, &t_base_s));

  auto result = calibration::Calibrate(problem, o.solver);
  if (!result.ok()) return result.status().WithContext(o.bag_path);
  s.result = *result;
  for (auto& p : s.result.keyframe_poses) p.t_s += t_base_s;  // back on the bag's clock
  s.calibrated_rig = rig;
  s.calibrated_rig.cam_from_robot = s.result.cam_from_robot;
  s.calibrated_rig.time_offset_s = s.result.time_offset_s;
  s.verdict = CalibrationVerdict(s, o.verdict);
  ROUGHLABEL_RETURN_IF_ERROR(WriteOutputs(problem.motion, t_base_s, t_start, &s));
  return s;
}

}  // namespace roughlabel::pipeline
