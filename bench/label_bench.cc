// Labeling throughput without point-to-plane (issue 3, "Speed"): frames per second and bag
// megabytes per second of `LabelSession` (PNG/TIFF/JPEG writing included), against a plain
// read of the same bag measured in the same process:
//   - raw:    reading the bag file's bytes (what the disk has to deliver);
//   - decode: BagReader::ForEachFrame with a visitor that does nothing (rosbag parsing and
//             image decoding, the floor for any labeler built on the reader).
// The ratios label/raw and label/decode are printed at the end.
//
// By default a synthetic bag is written first (1024x544 rgb8 at 10 Hz, IMU 200 Hz, odometry
// 50 Hz, a gentle curve at 8 m/s; LABEL_BENCH_FRAMES frames, default 60). Set LABEL_BENCH_BAG
// and LABEL_BENCH_RIG to measure an existing session instead (e.g. `roughlabel simulate`'s).
// The bag is read from the page cache after the first pass: the numbers are CPU cost, the
// disk's own speed comes on top for a cold read.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "roughlabel/io/bag_reader.h"
#include "roughlabel/io/bag_writer.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/float_tiff.h"
#include "roughlabel/labeling/perspective_labeler.h"
#include "roughlabel/labeling/render.h"
#include "roughlabel/pipeline/label_session.h"

namespace {

namespace fs = std::filesystem;
using namespace roughlabel;

struct Input {
  std::string dir, bag, rig;
  int frames = 0;
  double megabytes = 0.0;
};

const char* kRig = R"(topics: {imu: /imu/data, odom: /odom, image: /camera/left/image_rect_color,
         depth: /camera/depth, camera_info: /camera/left/camera_info}
camera: {width: 1024, height: 544, fx: 600, fy: 600, cx: 511.5, cy: 271.5}
imu_from_robot: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
cam_from_robot: [0, -1, 0, 0,
                 -0.207911691, 0, -0.978147601, -0.0354412528,
                 0.978147601, 0, -0.207911691, -0.314235449,
                 0, 0, 0, 1]
path_height_m: 2.0
gravity_mps2: 9.81
time_offset_s: 0.0
)";

// A ground-like texture: gradients plus deterministic hash noise (compresses like a photo
// more than a flat colour would).
cv::Mat Texture(int k) {
  cv::Mat img(544, 1024, CV_8UC3);
  uint32_t h = 2166136261u + static_cast<uint32_t>(k);
  for (int r = 0; r < img.rows; ++r) {
    cv::Vec3b* p = img.ptr<cv::Vec3b>(r);
    for (int c = 0; c < img.cols; ++c) {
      h = (h ^ static_cast<uint32_t>(c * 31 + r)) * 16777619u;
      const int n = static_cast<int>(h >> 27);  // 0..31
      p[c] = cv::Vec3b(static_cast<uint8_t>(90 + r / 8 + n), static_cast<uint8_t>(80 + r / 6 + n),
                       static_cast<uint8_t>(60 + ((c + 4 * k) / 16) % 40 + n));
    }
  }
  return img;
}

const Input& GetInput() {
  static Input input = [] {
    Input in;
    in.dir = (fs::temp_directory_path() / "roughlabel_label_bench").string();
    fs::create_directories(in.dir);
    const char* bag = std::getenv("LABEL_BENCH_BAG");
    const char* rig = std::getenv("LABEL_BENCH_RIG");
    if (bag && rig) {
      in.bag = bag;
      in.rig = rig;
    } else {
      const char* nf = std::getenv("LABEL_BENCH_FRAMES");
      const int frames = nf ? std::atoi(nf) : 60;
      in.bag = in.dir + "/bench.bag";
      in.rig = in.dir + "/rig.yaml";
      CHECK(io::WriteFileAtomic(in.rig, kRig).ok());
      auto w = io::BagWriter::Create(in.bag);
      CHECK(w.ok()) << w.status().message();
      const double duration = frames / 10.0 + 3.0;
      for (int i = 0; i < static_cast<int>(duration * 200); ++i) {
        ImuSample s;
        s.t_s = 10.0 + i * 0.005;
        const double rough = std::sin(i * 0.0021) > 0.3 ? 4.0 : 1.0;
        s.accel_mps2 = Eigen::Vector3d(0, 0, 9.81 + rough * std::sin(i * 1.7));
        s.gyro_radps = Eigen::Vector3d(0, 0, 0.1 * std::sin(i * 0.001));
        CHECK((*w)->WriteImu("/imu/data", s).ok());
        if (i % 4 == 0) CHECK((*w)->WriteOdometry("/odom", SpeedSample{s.t_s, 8.0, 0.0}).ok());
      }
      Eigen::Matrix3d K;
      K << 600, 0, 511.5, 0, 600, 271.5, 0, 0, 1;
      Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
      P.leftCols<3>() = K;
      for (int k = 0; k < frames; ++k) {
        const double t = 10.0 + k * 0.1;
        CHECK((*w)->WriteCameraInfo("/camera/left/camera_info", t, 1024, 544, K, P).ok());
        CHECK((*w)->WriteImage("/camera/left/image_rect_color", t, Texture(k), "rgb8").ok());
      }
      CHECK((*w)->Close().ok());
    }
    auto reader = io::BagReader::Open(in.bag);
    CHECK(reader.ok()) << reader.status().message();
    in.megabytes = (*reader)->size_bytes() / 1e6;
    CHECK((*reader)
              ->ForEachFrame("/camera/left/image_rect_color", "",
                             [&](const io::ImageFrame&, const io::ImageFrame*) {
                               ++in.frames;
                               return Status::Ok();
                             })
              .ok());
    return in;
  }();
  return input;
}

double g_raw_s = 0, g_decode_s = 0, g_label_s = 0, g_label_noov_s = 0, g_label_t2_s = 0;

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void SetCounters(benchmark::State& state, const Input& in) {
  state.counters["frames_per_s"] =
      benchmark::Counter(in.frames, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["MB_per_s"] =
      benchmark::Counter(in.megabytes, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_RawRead(benchmark::State& state) {
  const Input& in = GetInput();
  std::vector<char> buffer(8 << 20);
  double total = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    std::ifstream f(in.bag, std::ios::binary);
    uint64_t sum = 0;
    while (f.read(buffer.data(), buffer.size()) || f.gcount() > 0) {
      sum += static_cast<unsigned char>(buffer[0]);
      if (f.eof()) break;
    }
    benchmark::DoNotOptimize(sum);
    total += Seconds(t0);
  }
  g_raw_s = total / state.iterations();
  SetCounters(state, in);
}

void BM_DecodeRead(benchmark::State& state) {
  const Input& in = GetInput();
  double total = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto reader = io::BagReader::Open(in.bag);
    int n = 0;
    CHECK((*reader)->ReadImu("/imu/data").ok());
    CHECK((*reader)
              ->ForEachFrame("/camera/left/image_rect_color", "",
                             [&](const io::ImageFrame& f, const io::ImageFrame*) {
                               n += f.image.rows > 0;
                               return Status::Ok();
                             })
              .ok());
    benchmark::DoNotOptimize(n);
    total += Seconds(t0);
  }
  g_decode_s = total / state.iterations();
  SetCounters(state, in);
}

void Label(benchmark::State& state, bool overlays, int threads, double* out_seconds) {
  const Input& in = GetInput();
  pipeline::LabelOptions o;
  o.bag_path = in.bag;
  o.rig_path = in.rig;
  o.out_dir = in.dir + "/out";
  o.progress = false;
  o.write_overlays = overlays;
  o.threads = threads;
  double total = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(o.out_dir);
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    auto summary = pipeline::LabelSession(o);
    CHECK(summary.ok()) << summary.status().message();
    total += Seconds(t0);
    state.counters["frames_labeled"] = summary->frames_labeled;
  }
  *out_seconds = total / state.iterations();
  SetCounters(state, in);
}

void BM_Label(benchmark::State& state) { Label(state, true, 1, &g_label_s); }
void BM_LabelNoOverlays(benchmark::State& state) { Label(state, false, 1, &g_label_noov_s); }
void BM_LabelThreads2(benchmark::State& state) { Label(state, true, 2, &g_label_t2_s); }

// The parts of one frame's work, to see where the time goes.
struct FrameParts {
  cv::Mat rgb, metric, classes, speed, overlay;
  std::vector<labeling::LabelPoint> points;
};
const FrameParts& Parts() {
  static FrameParts p = [] {
    FrameParts f;
    f.rgb = Texture(3);
    for (int i = 0; i < 400; ++i) f.points.push_back({512.0 + 0.001 * i * i, 543.0 - i * 0.7, 9.0});
    labeling::LabelerOptions o;
    auto r = labeling::LabelRows(f.points, o);
    f.metric = r.metric;
    f.classes = r.classes;
    f.speed = labeling::VelocityMask(r.metric, 8.0);
    f.overlay = labeling::RenderOverlay(f.rgb, f.metric, imu::ImuClasses::kCoarse, {});
    return f;
  }();
  return p;
}
void BM_PartLabelRows(benchmark::State& state) {
  labeling::LabelerOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(labeling::LabelRows(Parts().points, o));
}
void BM_PartOverlay(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        labeling::RenderOverlay(Parts().rgb, Parts().metric, imu::ImuClasses::kCoarse, {}));
  }
}
// Encoding and writing as the pipeline does it.
void Encode(benchmark::State& state, const cv::Mat& image, const std::string& name,
            const std::vector<int>& params = {}) {
  const std::string path = GetInput().dir + "/" + name;
  for (auto _ : state) CHECK(io::WriteImageAtomic(path, image, params).ok());
}
void EncodeFloat(benchmark::State& state, const cv::Mat& image, const std::string& name) {
  const std::string path = GetInput().dir + "/" + name;
  for (auto _ : state) {
    CHECK(io::WriteFileAtomic(path, io::EncodeFloatTiff(image).value()).ok());
  }
}
void BM_PartImagePng(benchmark::State& s) {
  Encode(s, Parts().rgb, "image.png", {cv::IMWRITE_PNG_COMPRESSION, 1});
}
void BM_PartImagePngLevel3(benchmark::State& s) { Encode(s, Parts().rgb, "image3.png"); }
void BM_PartLabelPng(benchmark::State& s) { Encode(s, Parts().classes, "label.png"); }
void BM_PartValueTiff(benchmark::State& s) { EncodeFloat(s, Parts().metric, "value.tiff"); }
void BM_PartSpeedTiff(benchmark::State& s) { EncodeFloat(s, Parts().speed, "speed.tiff"); }
void BM_PartValueTiffOpenCV(benchmark::State& s) { Encode(s, Parts().metric, "value_cv.tiff"); }
void BM_PartOverlayJpg(benchmark::State& s) { Encode(s, Parts().overlay, "overlay.jpg"); }
BENCHMARK(BM_PartLabelRows)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PartOverlay)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PartImagePng)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PartImagePngLevel3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PartLabelPng)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PartValueTiffOpenCV)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PartValueTiff)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PartSpeedTiff)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PartOverlayJpg)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_RawRead)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_DecodeRead)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Label)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_LabelNoOverlays)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_LabelThreads2)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  const Input& in = GetInput();
  std::printf("\nbag: %s, %.1f MB, %d frames\n", in.bag.c_str(), in.megabytes, in.frames);
  if (g_raw_s > 0 && g_decode_s > 0 && g_label_s > 0) {
    std::printf("raw read     %8.3f s  %7.1f MB/s\n", g_raw_s, in.megabytes / g_raw_s);
    std::printf("decode read  %8.3f s  %7.1f MB/s  %6.1f frames/s\n", g_decode_s,
                in.megabytes / g_decode_s, in.frames / g_decode_s);
    std::printf("label        %8.3f s  %7.1f MB/s  %6.1f frames/s\n", g_label_s,
                in.megabytes / g_label_s, in.frames / g_label_s);
    if (g_label_noov_s > 0) {
      std::printf("label -ovl   %8.3f s  %7.1f MB/s  %6.1f frames/s\n", g_label_noov_s,
                  in.megabytes / g_label_noov_s, in.frames / g_label_noov_s);
    }
    if (g_label_t2_s > 0) {
      std::printf("label 2 thr  %8.3f s  %7.1f MB/s  %6.1f frames/s\n", g_label_t2_s,
                  in.megabytes / g_label_t2_s, in.frames / g_label_t2_s);
    }
    std::printf("ratio label / raw read    = %.2f\n", g_label_s / g_raw_s);
    std::printf("ratio label / decode read = %.2f\n", g_label_s / g_decode_s);
  }
  benchmark::Shutdown();
  return 0;
}
