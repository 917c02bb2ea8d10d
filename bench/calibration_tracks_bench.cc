// Accuracy bench of the calibration's front end on a simulated session (needs its truth/ and
// default world options: the world is rebuilt from the seed and duration in truth/rig.yaml):
//   1. KLT track error against the truth: each track's reference point is where the ray of
//      its first observation meets the true surface (seen from the true camera pose of
//      truth/frames.csv); its later observations are compared with the reference's
//      reprojections, by the observation's age in keyframes (drift). The measured depth is
//      compared with the true surface along each observation's own ray;
//   2. the joint solve on the real tracks, on "perfect" tracks (the same observations moved to
//      the reference's reprojections, depth to its true z) and on the real tracks cut into
//      segments of 2-8 keyframes, each against the true rig.
// Run: build/bench/calibration_tracks_bench S [coarse_offset_s [only [modes]]]
//      (S from `roughlabel simulate --out S`; the offset where the keyframe poses live,
//      default 0.036 s, about what the coarse search finds on default sessions; `only`: solve
//      only the runs whose name contains it; modes: comma-separated, "translation_klt" for
//      the front end without the affine refinement, "accelerometer" for the solve with the
//      accelerometer factor)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>

#include "roughlabel/calibration/calibrator.h"
#include "roughlabel/calibration/keyframes.h"
#include "roughlabel/calibration/session_front_end.h"
#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/rig_io.h"
#include "roughlabel/sim/simulator.h"

namespace {

using namespace roughlabel;
using namespace roughlabel::calibration;

std::string g_only;  // argv[3]: solve only the runs whose name contains this

// The speed-scale error assumes the simulator's default odometry, which reports 1.02 x the
// true speed (sim::OdometryOptions::scale_error), so a right speed scale is 1 / 1.02.
void Report(const std::string& name, const StatusOr<CalibrationResult>& r, const Rig& truth) {
  if (!r.ok()) {
    std::printf("%-34s failed: %s\n", name.c_str(), r.status().message().c_str());
    return;
  }
  // Rotation error as a left perturbation of robot_from_cam (robot axes), in degrees.
  const Eigen::Matrix3d e = r->cam_from_robot.linear().transpose() * truth.cam_from_robot.linear();
  const Eigen::Vector3d w =
      0.5 * Eigen::Vector3d(e(2, 1) - e(1, 2), e(0, 2) - e(2, 0), e(1, 0) - e(0, 1)) * 180.0 / M_PI;
  const Eigen::Vector3d dp = 100.0 * (r->cam_from_robot.inverse().translation() -
                                      truth.cam_from_robot.inverse().translation());
  std::printf(
      "%-34s rotation err r/p/y %+.3f %+.3f %+.3f deg | camera x/y/z err %+.2f %+.2f %+.2f cm | "
      "offset err %+.2f ms | speed scale x 1.02 %+.3f %% | RMS %.3f px\n",
      name.c_str(), w.x(), w.y(), w.z(), dp.x(), dp.y(), dp.z(),
      1e3 * (r->time_offset_s - truth.time_offset_s), 100.0 * (r->speed_scale * 1.02 - 1.0),
      r->final_reprojection_rms_px);
  // The posterior sigmas of the same quantities (rig block: rotation deg, camera cm).
  if (r->parameters.size() >= 6 && std::isfinite(r->parameters[0].posterior_sigma)) {
    std::printf("%-34s   sigma r/p/y %.3f %.3f %.3f deg | camera x/y/z sigma %.2f %.2f %.2f cm\n",
                "", r->parameters[0].posterior_sigma * 180 / M_PI,
                r->parameters[1].posterior_sigma * 180 / M_PI,
                r->parameters[2].posterior_sigma * 180 / M_PI,
                100 * r->parameters[3].posterior_sigma, 100 * r->parameters[4].posterior_sigma,
                100 * r->parameters[5].posterior_sigma);
  }
}

template <typename F>
void Run(const std::string& name, F solve, const Rig& truth) {
  if (name.find(g_only) == std::string::npos) return;
  Report(name, solve(), truth);
}

// True world_from_cam per frame, keyed by the frame stamp (relative, 10 µs).
std::map<long long, Eigen::Isometry3d> ReadTruthFrames(const std::string& path, double t_base) {
  std::map<long long, Eigen::Isometry3d> out;
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);  // index,stamp_s,...,cam_x,cam_y,cam_z,cam_qw,cam_qx,cam_qy,cam_qz
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::stod(c));
    if (v.size() < 17) continue;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(v[10], v[11], v[12]);
    t.linear() = Eigen::Quaterniond(v[13], v[14], v[15], v[16]).normalized().toRotationMatrix();
    out[std::llround((v[1] - t_base) * 1e5)] = t;
  }
  return out;
}

// The seed and duration from the comment `roughlabel simulate` writes into truth/rig.yaml:
// "... (seed N, duration D s)".
bool ReadSimulationSeed(const std::string& rig_path, uint64_t* seed, double* duration_s) {
  std::ifstream f(rig_path);
  for (std::string line; std::getline(f, line);) {
    const size_t at = line.find("(seed ");
    unsigned long long n = 0;
    double d = 0.0;
    if (at != std::string::npos &&
        std::sscanf(line.c_str() + at, "(seed %llu, duration %lf s)", &n, &d) == 2) {
      *seed = n;
      *duration_s = d;
      return true;
    }
  }
  return false;
}

// Camera z where the ray through `pixel` from `world_from_cam` first meets the true surface
// (1 cm steps from 0.3 m, then bisection to 0.01 mm); NaN if it does not within 60 m.
double SurfaceDepth(const sim::World& world, const PinholeCamera& cam,
                    const Eigen::Isometry3d& world_from_cam, const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d d =
      world_from_cam.linear() *
      Eigen::Vector3d((pixel.x() - cam.cx) / cam.fx, (pixel.y() - cam.cy) / cam.fy, 1.0);
  const Eigen::Vector3d o = world_from_cam.translation();
  auto gap = [&](double t) {
    const Eigen::Vector3d p = o + t * d;
    return p.z() - world.Height(p.x(), p.y());
  };
  const double step = 0.01 / d.norm();
  double t = 0.3;
  if (gap(t) < 0.0) return std::numeric_limits<double>::quiet_NaN();
  for (; t < 60.0; t += step) {
    if (gap(t + step) >= 0.0) continue;
    double a = t, b = t + step;
    while (b - a > 1e-5) {
      const double m = 0.5 * (a + b);
      (gap(m) >= 0.0 ? a : b) = m;
    }
    return 0.5 * (a + b);  // t is the camera z: the ray's z component is 1
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The front end and keyframes as in `roughlabel calibrate` (its default flags), with the
// keyframes at `offset0_s` instead of the coarse search's and the tracks uncut. Returns the
// front end (its frames and keyframes) and the problem; false (and a message) on failure.
bool RunFrontEnd(const io::BagReader& bag, const Rig& rig, SessionInputs inputs, double offset0_s,
                 const std::string& modes, std::optional<SessionFrontEnd>* front_end,
                 CalibrationProblem* problem) {
  FrontEndOptions fo;
  fo.features.max_features = 250;
  if (modes.find("translation_klt") != std::string::npos) fo.features.affine_refinement = false;
  fo.keyframes.max_keyframes = 300;
  fo.keyframes.max_track_keyframes = 0;
  fo.coarse_time_offset_search = false;
  fo.initial_time_offset_s = offset0_s;
  fo.min_duration_s = 0.0;  // a bench reports, it does not refuse
  fo.min_moving_speed_mps = 0.0;
  fo.min_keyframes = 0;
  fo.min_tracks = 0;
  auto created = SessionFrontEnd::Create(std::move(inputs), fo);
  if (!created.ok()) {
    std::fprintf(stderr, "%s\n", created.status().message().c_str());
    return false;
  }
  SessionFrontEnd& f = front_end->emplace(std::move(*created));
  Status status = bag.ForEachFrame(
      rig.topics.image, rig.topics.depth,
      [&](const io::ImageFrame& image, const io::ImageFrame* depth) -> Status {
        f.FeedFrame(image.image, depth ? depth->image : cv::Mat(), image.stamp_s, image.index);
        return Status::Ok();
      });
  if (status.ok()) status = f.EndFrames();
  auto built = status.ok() ? f.BuildProblem() : StatusOr<CalibrationProblem>(status);
  if (!built.ok()) {
    std::fprintf(stderr, "%s\n", built.status().message().c_str());
    return false;
  }
  *problem = std::move(*built);
  return true;
}

// The depth noise's draws, one sequence over every track.
struct DepthNoise {
  std::mt19937 rng{1};
  std::normal_distribution<double> normal{0.0, 1.0};
  double Draw() { return normal(rng); }
};

// The problem's tracks moved onto the truth, and the real tracks' errors against it.
struct PerfectTracks {
  CalibrationProblem perfect;                        // true pixels, true depth
  CalibrationProblem perfect_pixels;                 // true pixels, the measured depth
  CalibrationProblem perfect_noisy;                  // true pixels, true depth + the sim's noise
  std::map<int, std::array<double, 2>> depth_error;  // by 5 m bins: sum relative error, count
  std::array<double, 3> along_flow{};                // sum along, sum across, count
  std::map<int, std::array<double, 3>> by_age;       // sum |e|, count > 2 px, count
};

// One track against the truth: `x` is its reference point (world); the kept observations go
// to the perfect problems' track t.
void CompareTrack(const Track& track, size_t t, const Eigen::Vector3d& x, const sim::World& world,
                  const PinholeCamera& cam, const std::vector<Eigen::Isometry3d>& world_from_cam,
                  DepthNoise* noise, PerfectTracks* out) {
  const auto& obs = track.observations;
  std::vector<TrackObservation> kept, kept_measured_depth, kept_noisy;
  for (const auto& o : obs) {
    const Eigen::Vector3d pc = world_from_cam[o.keyframe].inverse() * x;
    if (pc.z() < 0.5) continue;
    const Eigen::Vector2d uv(cam.fx * pc.x() / pc.z() + cam.cx, cam.fy * pc.y() / pc.z() + cam.cy);
    const double e = (o.pixel - uv).norm();
    if (e > 5.0) continue;  // a lost track, not drift
    auto& s = out->by_age[std::min(o.keyframe - obs.front().keyframe, 12)];
    s[0] += e;
    s[1] += e > 2.0;
    s[2] += 1;
    TrackObservation q = o;
    q.pixel = uv;
    kept_measured_depth.push_back(q);
    if (std::isfinite(q.depth_m)) q.depth_m = pc.z();
    kept.push_back(q);
    // The simulator's stereo noise (sim::DepthNoiseOptions: 0.15 px disparity, 0.21 m
    // baseline) drawn afresh, unbiased by construction.
    if (std::isfinite(o.depth_m)) {  // the measured depth against the true z, by range
      const double z = SurfaceDepth(world, cam, world_from_cam[o.keyframe], o.pixel);
      if (std::isfinite(z)) {
        auto& d = out->depth_error[std::min(static_cast<int>(z / 5.0), 4)];
        d[0] += (o.depth_m - z) / z;
        d[1] += 1;
      }
    }
    TrackObservation n = q;
    if (std::isfinite(n.depth_m)) {
      n.depth_m += noise->Draw() * n.depth_m * n.depth_m * 0.15 / (cam.fx * 0.21);
    }
    kept_noisy.push_back(n);
    // The error's component along the image motion since the previous observation.
    if (!kept.empty() && kept.size() >= 2) {
      const Eigen::Vector2d flow = uv - kept[kept.size() - 2].pixel;
      if (flow.norm() > 1.0) {
        const Eigen::Vector2d dir = flow.normalized();
        const Eigen::Vector2d err = o.pixel - uv;
        out->along_flow[0] += err.dot(dir);
        out->along_flow[1] += err.x() * dir.y() - err.y() * dir.x();
        out->along_flow[2] += 1;
      }
    }
  }
  out->perfect.tracks[t].observations = kept;
  out->perfect_pixels.tracks[t].observations = kept_measured_depth;
  out->perfect_noisy.tracks[t].observations = kept_noisy;
}

// Each track's reference point is where the ray of its first observation meets the true
// surface; tracks whose reference misses the surface or that lose their rays are dropped.
PerfectTracks MakePerfectTracks(const CalibrationProblem& problem, const sim::World& world,
                                const std::vector<Eigen::Isometry3d>& world_from_cam) {
  const PinholeCamera& cam = problem.camera;
  PerfectTracks out;
  out.perfect = out.perfect_pixels = out.perfect_noisy = problem;
  DepthNoise noise;
  for (size_t t = 0; t < problem.tracks.size(); ++t) {
    const TrackObservation& first = problem.tracks[t].observations.front();
    const Eigen::Isometry3d& T0 = world_from_cam[first.keyframe];
    const double z0 = SurfaceDepth(world, cam, T0, first.pixel);
    if (!std::isfinite(z0)) {
      out.perfect.tracks[t].observations.clear();
      out.perfect_pixels.tracks[t].observations.clear();
      out.perfect_noisy.tracks[t].observations.clear();
      continue;
    }
    const Eigen::Vector3d x = T0 * (z0 * Eigen::Vector3d((first.pixel.x() - cam.cx) / cam.fx,
                                                         (first.pixel.y() - cam.cy) / cam.fy, 1.0));
    CompareTrack(problem.tracks[t], t, x, world, cam, world_from_cam, &noise, &out);
  }
  for (CalibrationProblem* p : {&out.perfect, &out.perfect_pixels, &out.perfect_noisy}) {
    auto& tracks = p->tracks;
    tracks.erase(std::remove_if(tracks.begin(), tracks.end(),
                                [](const auto& tr) { return tr.observations.size() < 2; }),
                 tracks.end());
  }
  return out;
}

void PrintTrackErrors(const PerfectTracks& p, size_t num_tracks, size_t num_keyframes) {
  std::printf("%zu tracks in >= 2 of %zu keyframes; error against the truth by age:\n", num_tracks,
              num_keyframes);
  for (const auto& [age, s] : p.by_age) {
    std::printf("  %2d%s keyframes after the first: mean %.3f px, %.1f %% above 2 px (n %.0f)\n",
                age, age == 12 ? "+" : " ", s[0] / s[2], 100.0 * s[1] / s[2], s[2]);
  }
  for (const auto& [bin, d] : p.depth_error) {
    std::printf("  measured depth %2d-%2d%s m: mean relative error %+.3f %% (n %.0f)\n", 5 * bin,
                5 * bin + 5, bin == 4 ? "+" : " ", 100.0 * d[0] / d[1], d[1]);
  }
  std::printf("  error along the image motion: mean %+.4f px, across it %+.4f px (n %.0f)\n",
              p.along_flow[0] / p.along_flow[2], p.along_flow[1] / p.along_flow[2],
              p.along_flow[2]);
}

// The information bound on the camera's lateral offset y: the camera's forward speed is
// v - ω y, so with a perfectly known camera motion y is a regression of the odometry's
// white speed noise (density q) on the yaw rate: sigma_y >= q / sqrt(∫ω² dt).
void PrintLateralBound(const CalibrationProblem& problem, double offset0) {
  const std::vector<MotionSample>& motion = problem.motion;
  double w2 = 0.0;
  const double t0 = problem.keyframe_stamps_s.front() + offset0;
  const double t1 = problem.keyframe_stamps_s.back() + offset0;
  for (size_t i = 1; i < motion.size(); ++i) {
    if (motion[i].t_s < t0 || motion[i].t_s > t1) continue;
    const double w = 0.5 * (motion[i].yaw_rate_radps + motion[i - 1].yaw_rate_radps);
    w2 += w * w * (motion[i].t_s - motion[i - 1].t_s);
  }
  std::printf(
      "information bound on camera y: odometry white noise %.5f m/s*s^0.5, "
      "integral of yaw rate^2 %.3f rad^2/s -> sigma_y >= %.2f cm\n",
      problem.speed_noise_density, w2, 100.0 * problem.speed_noise_density / std::sqrt(w2));
}

// 2. The joint solve on the real, perfect and cut tracks.
void SolveAll(const CalibrationProblem& problem, const PerfectTracks& p,
              const SessionFrontEnd& front_end, double offset0, const std::string& modes,
              const Rig& truth) {
  CalibrationOptions co;
  co.ceres.num_threads = 2;
  co.accelerometer_factor = modes.find("accelerometer") != std::string::npos;
  Run(
      "real tracks, no length limit", [&] { return Calibrate(problem, co); }, truth);
  Run(
      "perfect tracks", [&] { return Calibrate(p.perfect, co); }, truth);
  CalibrationProblem perfect4 = p.perfect;  // cut like the real ones (max_track_keyframes = 4)
  perfect4.tracks = SplitTracks(p.perfect.tracks, 4);
  Run(
      "perfect tracks, segments of 4", [&] { return Calibrate(perfect4, co); }, truth);
  Run(
      "perfect pixels, measured depth", [&] { return Calibrate(p.perfect_pixels, co); }, truth);
  Run(
      "perfect pixels, true depth + noise", [&] { return Calibrate(p.perfect_noisy, co); }, truth);
  PrintLateralBound(problem, offset0);
  CalibrationOptions tight = co;  // near-exact vision and only the odometry's white noise
  tight.pixel_sigma_px = 0.05;
  tight.depth_sigma0_m = 0.002;
  tight.dr_speed_sigma_mps = 0.0;
  tight.dr_min_sigma_m = 1e-4;
  Run(
      "perfect tracks, 0.05 px, white DR", [&] { return Calibrate(p.perfect, tight); }, truth);
  for (int len : {2, 4, 8}) {
    CalibrationProblem cut = problem;
    cut.tracks = TracksAtKeyframes(front_end.frames(), front_end.keyframes(), len);
    Run(
        "real tracks, segments of " + std::to_string(len), [&] { return Calibrate(cut, co); },
        truth);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SESSION_DIR [coarse_offset_s]\n", argv[0]);
    return 1;
  }
  const std::string dir = argv[1];
  const double offset0 = argc > 2 ? std::atof(argv[2]) : 0.036;
  if (argc > 3) g_only = argv[3];
  const std::string modes = argc > 4 ? argv[4] : "";
  auto rig_or = io::LoadRig(dir + "/rig_nominal.yaml");
  auto truth_or = io::LoadRig(dir + "/truth/rig.yaml");
  auto bag_or = io::BagReader::Open(dir + "/session.bag");
  if (!rig_or.ok() || !truth_or.ok() || !bag_or.ok()) {
    std::fprintf(stderr, "%s: needs rig_nominal.yaml, truth/rig.yaml and session.bag\n",
                 dir.c_str());
    return 1;
  }
  const Rig rig = *rig_or, truth = *truth_or;
  const auto& bag = *bag_or;
  auto imu = bag->ReadImu(rig.topics.imu);
  auto speed = bag->ReadSpeed(rig.topics.odom);
  auto info = bag->ReadCameraInfo(rig.topics.camera_info);
  if (!imu.ok() || !speed.ok() || !info.ok() || !info->has_value() || imu->empty()) {
    std::fprintf(stderr, "%s: IMU, odometry or CameraInfo missing\n", dir.c_str());
    return 1;
  }
  PinholeCamera cam;
  cam.fx = (*info)->P(0, 0);
  cam.fy = (*info)->P(1, 1);
  cam.cx = (*info)->P(0, 2);
  cam.cy = (*info)->P(1, 2);
  cam.width = (*info)->width;
  cam.height = (*info)->height;
  const double t_base = imu->front().t_s;  // the front end's times are relative to it
  const auto truth_frames = ReadTruthFrames(dir + "/truth/frames.csv", t_base);
  sim::SimulatorOptions sim_options;
  if (!ReadSimulationSeed(dir + "/truth/rig.yaml", &sim_options.seed,
                          &sim_options.drive.duration_s)) {
    std::fprintf(stderr, "%s/truth/rig.yaml: no \"(seed N, duration D s)\" comment\n", dir.c_str());
    return 1;
  }
  const auto scenario = sim::BuildScenario(sim_options);
  if (!scenario.ok()) {
    std::fprintf(stderr, "%s\n", scenario.status().message().c_str());
    return 1;
  }
  std::optional<SessionFrontEnd> front_end;
  CalibrationProblem problem;
  if (!RunFrontEnd(*bag, rig, {std::move(*imu), std::move(*speed), cam, rig}, offset0, modes,
                   &front_end, &problem)) {
    return 1;
  }
  std::vector<Eigen::Isometry3d> world_from_cam;
  for (double s : problem.keyframe_stamps_s) {
    const auto it = truth_frames.find(std::llround(s * 1e5));
    if (it == truth_frames.end()) {
      std::fprintf(stderr, "no truth for the frame stamped %.6f\n", s + t_base);
      return 1;
    }
    world_from_cam.push_back(it->second);
  }
  // 1. Track error against the truth, and the perfect tracks.
  const PerfectTracks perfect = MakePerfectTracks(problem, scenario->world, world_from_cam);
  PrintTrackErrors(perfect, problem.tracks.size(), problem.keyframe_stamps_s.size());
  SolveAll(problem, perfect, *front_end, offset0, modes, truth);
  return 0;
}
