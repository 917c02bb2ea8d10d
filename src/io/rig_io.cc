#include "roughlabel/io/rig_io.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>
#include <type_traits>

#include "roughlabel/io/files.h"
#include "yaml_tree.h"

namespace roughlabel::io {

namespace {

std::string FormatNumber(double v);

std::string Where(const std::string& source, const std::string& key) {
  return source + ": key `" + key + "`";
}

Status CheckKeys(const YAML::Node& node, const std::set<std::string>& allowed,
                 const std::string& source, const std::string& prefix) {
  if (!node.IsMap()) {
    const std::string name = prefix.substr(0, prefix.size() - 1);  // "camera." -> "camera"
    return Status::Error(Where(source, name) + " must be a mapping (`key: value` lines)");
  }
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (allowed.count(key) == 0) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      return Status::Error(source + ": unknown key `" + prefix + key + "` (allowed: " + list + ")");
    }
  }
  return Status::Ok();
}

template <typename T>
StatusOr<T> Get(const YAML::Node& node, const std::string& key, const std::string& source,
                const std::string& full_key) {
  const YAML::Node child = node[key];
  if (!child) return Status::Error(source + ": missing key `" + full_key + "`");
  constexpr bool kScalar = std::is_arithmetic_v<T> || std::is_same_v<T, std::string>;
  if constexpr (std::is_same_v<T, std::string>) {
    if (child.IsNull()) return std::string();  // `depth:` or `depth: ""`: no topic
  }
  if (kScalar && !child.IsScalar()) {
    return Status::Error(Where(source, full_key) + " must be a single value, not a " +
                         (child.IsMap()        ? "mapping"
                          : child.IsSequence() ? "list"
                                               : "null"));
  }
  if (!kScalar && !child.IsSequence()) {
    return Status::Error(Where(source, full_key) + " must be a list like [1, 2, 3]");
  }
  try {
    return child.as<T>();
  } catch (const YAML::Exception&) {
    return Status::Error(Where(source, full_key) + " has a value of the wrong type");
  }
}

// A finite number in [lo, hi]; `unit` and `hint` go into the message.
Status CheckRange(double value, double lo, double hi, const std::string& source,
                  const std::string& key, const std::string& unit) {
  if (std::isfinite(value) && value >= lo && value <= hi) return Status::Ok();
  return Status::Error(Where(source, key) + " is " + FormatNumber(value) + ", must be a finite " +
                       "number in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "] " + unit);
}

// ROS names are letters, digits, '_', '/' and '~'; '.' and '-' are let through for drivers
// that use them. Anything else (spaces, quotes, ':') is refused: it is a typo or garbage,
// and RigToYaml writes topics unquoted.
Status CheckTopicName(const std::string& topic, const std::string& source, const std::string& key) {
  if (!topic.empty() && !std::isalnum(static_cast<unsigned char>(topic[0])) && topic[0] != '/' &&
      topic[0] != '~' && topic[0] != '_') {
    return Status::Error(Where(source, key) + " '" + topic +
                         "' is not a ROS topic name (it must start with a letter, / ~ or _)");
  }
  for (const char c : topic) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '~' ||
        c == '.' || c == '-') {
      continue;
    }
    return Status::Error(Where(source, key) + " '" + topic +
                         "' is not a ROS topic name (letters, digits, _ / ~ . - only)");
  }
  return Status::Ok();
}

constexpr int kMaxImageSide = 100000;  // pixels; same bound as a CameraInfo (ros_messages.h)
constexpr double kMaxFocalPx = PinholeCamera::kMaxFocalPx;
constexpr double kMaxAbsTimeOffsetS = 10.0;

// The camera block's values (fx = fy = cx = cy = 0 means "from CameraInfo"); `prefix` is
// "camera." or "cam0." for messages.
Status CheckCameraValues(const PinholeCamera& c, const std::string& source, bool kalibr) {
  const std::string w = kalibr ? "cam0.resolution" : "camera.width";
  const std::string h = kalibr ? "cam0.resolution" : "camera.height";
  if (c.width < 1 || c.width > kMaxImageSide || c.height < 1 || c.height > kMaxImageSide) {
    return Status::Error(Where(source, kalibr ? w : w + "` / `" + h) + ": " +
                         std::to_string(c.width) + "x" + std::to_string(c.height) +
                         " must be in [1, " + std::to_string(kMaxImageSide) + "] pixels");
  }
  const bool unset = c.fx == 0 && c.fy == 0 && c.cx == 0 && c.cy == 0;
  if (unset && !kalibr) return Status::Ok();
  const std::string k = kalibr ? "cam0.intrinsics" : "camera.";
  for (const auto& [name, v] : {std::pair<const char*, double>{"fx", c.fx}, {"fy", c.fy}}) {
    if (!(std::isfinite(v) && v > 0 && v <= kMaxFocalPx)) {
      return Status::Error(Where(source, kalibr ? k : k + name) + ": " + name + " = " +
                           FormatNumber(v) + " must be in (0, 1e6] pixels");
    }
  }
  ROUGHLABEL_RETURN_IF_ERROR(CheckRange(c.cx, -c.width, 2.0 * c.width, source,
                                        kalibr ? k + " (cx)" : k + "cx",
                                        "pixels (-width .. 2 x width)"));
  ROUGHLABEL_RETURN_IF_ERROR(CheckRange(c.cy, -c.height, 2.0 * c.height, source,
                                        kalibr ? k + " (cy)" : k + "cy",
                                        "pixels (-height .. 2 x height)"));
  return Status::Ok();
}

template <typename T>
Status GetOptional(const YAML::Node& node, const std::string& key, const std::string& source,
                   const std::string& full_key, T* value) {
  if (!node[key]) return Status::Ok();
  ROUGHLABEL_ASSIGN_OR_RETURN(*value, Get<T>(node, key, source, full_key));
  return Status::Ok();
}

StatusOr<Eigen::Isometry3d> GetTransform(const YAML::Node& node, const std::string& key,
                                         const std::string& source) {
  ROUGHLABEL_ASSIGN_OR_RETURN(auto values, Get<std::vector<double>>(node, key, source, key));
  auto t = TransformFromRowMajor(values, key);
  if (!t.ok()) return t.status().WithContext(source);
  return t;
}

// `distortion_model` and `distortion_coeffs` of a camera block (prefix "cam0." or "camera."):
// both or neither; the model's name is checked where the images are rectified
// (pipeline/frame_rectification.h), the numbers here.
Status GetLens(const YAML::Node& cam, const std::string& source, const std::string& prefix,
               Rig* rig) {
  const bool model = static_cast<bool>(cam["distortion_model"]);
  const bool coeffs = static_cast<bool>(cam["distortion_coeffs"]);
  if (!model && !coeffs) return Status::Ok();
  if (model != coeffs) {
    return Status::Error(
        Where(source, prefix + (model ? "distortion_coeffs" : "distortion_model")) +
        " is missing: give both `distortion_model` and `distortion_coeffs` (or "
        "neither, for rectified images)");
  }
  ROUGHLABEL_ASSIGN_OR_RETURN(
      rig->distortion_model,
      Get<std::string>(cam, "distortion_model", source, prefix + "distortion_model"));
  ROUGHLABEL_ASSIGN_OR_RETURN(
      rig->distortion_coeffs,
      Get<std::vector<double>>(cam, "distortion_coeffs", source, prefix + "distortion_coeffs"));
  for (double d : rig->distortion_coeffs) {
    if (!std::isfinite(d)) {
      return Status::Error(Where(source, prefix + "distortion_coeffs") + " holds " +
                           FormatNumber(d) + ": every coefficient must be a finite number");
    }
  }
  return Status::Ok();
}

StatusOr<Rig> ParseKalibr(const YAML::Node& root, const std::string& source) {
  const YAML::Node cam = root["cam0"];
  if (!cam.IsMap()) return Status::Error(Where(source, "cam0") + " must be a mapping");
  Rig rig;
  // Kalibr writes T_cam_imu as four rows of four numbers.
  std::vector<double> values;
  if (!cam["T_cam_imu"]) return Status::Error(source + ": missing key `cam0.T_cam_imu`");
  if (!cam["T_cam_imu"].IsSequence()) {
    return Status::Error(Where(source, "cam0.T_cam_imu") + " must be a 4x4 matrix of numbers");
  }
  try {
    for (const auto& row : cam["T_cam_imu"]) {
      if (row.IsSequence()) {
        for (const auto& v : row) values.push_back(v.as<double>());
      } else {
        values.push_back(row.as<double>());
      }
    }
  } catch (const YAML::Exception&) {
    return Status::Error(Where(source, "cam0.T_cam_imu") + " must be a 4x4 matrix of numbers");
  }
  ROUGHLABEL_ASSIGN_OR_RETURN(const Eigen::Isometry3d cam_from_imu,
                              TransformFromRowMajor(values, "cam0.T_cam_imu"));
  // The robot frame is the IMU frame for a Kalibr calibration.
  rig.imu_from_robot = Eigen::Isometry3d::Identity();
  rig.cam_from_robot = cam_from_imu;
  ROUGHLABEL_RETURN_IF_ERROR(
      GetOptional(cam, "timeshift_cam_imu", source, "cam0.timeshift_cam_imu", &rig.time_offset_s));
  ROUGHLABEL_RETURN_IF_ERROR(CheckRange(rig.time_offset_s, -kMaxAbsTimeOffsetS, kMaxAbsTimeOffsetS,
                                        source, "cam0.timeshift_cam_imu", "s"));
  if (cam["intrinsics"]) {
    ROUGHLABEL_ASSIGN_OR_RETURN(
        auto k, Get<std::vector<double>>(cam, "intrinsics", source, "cam0.intrinsics"));
    if (k.size() != 4) return Status::Error(Where(source, "cam0.intrinsics") + " needs 4 numbers");
    rig.camera.fx = k[0];
    rig.camera.fy = k[1];
    rig.camera.cx = k[2];
    rig.camera.cy = k[3];
  }
  if (cam["resolution"]) {
    ROUGHLABEL_ASSIGN_OR_RETURN(
        auto res, Get<std::vector<int>>(cam, "resolution", source, "cam0.resolution"));
    if (res.size() != 2)
      return Status::Error(Where(source, "cam0.resolution") + " needs 2 numbers");
    rig.camera.width = res[0];
    rig.camera.height = res[1];
  }
  if (cam["intrinsics"] || cam["resolution"]) {
    ROUGHLABEL_RETURN_IF_ERROR(CheckCameraValues(rig.camera, source, /*kalibr=*/true));
  }
  ROUGHLABEL_RETURN_IF_ERROR(GetLens(cam, source, "cam0.", &rig));
  if (cam["camera_model"]) {
    ROUGHLABEL_ASSIGN_OR_RETURN(const std::string model,
                                Get<std::string>(cam, "camera_model", source, "cam0.camera_model"));
    if (model != "pinhole") {
      return Status::Error(Where(source, "cam0.camera_model") + " is '" + model +
                           "': roughlabel reads Kalibr's pinhole camera (with radtan or "
                           "equidistant distortion) only; recalibrate with `pinhole-radtan` or "
                           "`pinhole-equi`");
    }
  }
  ROUGHLABEL_RETURN_IF_ERROR(
      GetOptional(cam, "rostopic", source, "cam0.rostopic", &rig.topics.image));
  ROUGHLABEL_RETURN_IF_ERROR(CheckTopicName(rig.topics.image, source, "cam0.rostopic"));
  return rig;
}

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

std::string FormatTransform(const Eigen::Isometry3d& t) {
  const std::vector<double> v = RowMajorFromTransform(t);
  std::ostringstream s;
  s << "[";
  for (size_t i = 0; i < v.size(); ++i) {
    s << (i ? ", " : "") << FormatNumber(v[i]);
    if (i % 4 == 3 && i + 1 < v.size()) s << "\n   ";
  }
  s << "]";
  return s.str();
}

}  // namespace

StatusOr<Eigen::Isometry3d> TransformFromRowMajor(const std::vector<double>& values,
                                                  const std::string& key) {
  if (values.size() != 16) {
    return Status::Error("key `" + key + "` needs 16 numbers (a 4x4 row-major matrix), got " +
                         std::to_string(values.size()));
  }
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = values[r * 4 + c];
  }
  if (!m.allFinite()) return Status::Error("key `" + key + "` has a non-finite number");
  if (std::abs(m(3, 0)) > 1e-9 || std::abs(m(3, 1)) > 1e-9 || std::abs(m(3, 2)) > 1e-9 ||
      std::abs(m(3, 3) - 1.0) > 1e-9) {
    return Status::Error("key `" + key + "`: the last row must be 0 0 0 1");
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-6 || R.determinant() < 0.0) {
    return Status::Error("key `" + key + "`: the rotation block is not a rotation (R^T R - I = " +
                         FormatNumber(orth) + ", det " + FormatNumber(R.determinant()) +
                         "); write it with at least 7 significant digits");
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // Re-orthonormalise so downstream code sees an exact rotation.
  t.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

std::vector<double> RowMajorFromTransform(const Eigen::Isometry3d& transform) {
  const Eigen::Matrix4d m = transform.matrix();
  std::vector<double> v(16);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) v[r * 4 + c] = m(r, c);
  }
  return v;
}

namespace {
StatusOr<Rig> ParseOurRig(const YAML::Node& root, const std::string& source);
}  // namespace

StatusOr<Rig> ParseRigYaml(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) return Status::Error(source + ": a rig file must be a YAML mapping");
  ROUGHLABEL_RETURN_IF_ERROR(internal::CheckYamlTree(root, source));
  try {
    if (root["cam0"]) return ParseKalibr(root, source);
    return ParseOurRig(root, source);
  } catch (const YAML::Exception& e) {
    // Every access above checks its node's kind; this is the net under them.
    return Status::Error(source + ": unexpected YAML structure: " + e.what());
  }
}

namespace {

StatusOr<Rig> ParseOurRig(const YAML::Node& root, const std::string& source) {
  // Sections the calibration writes next to the rig keys; readers ignore them.
  const std::set<std::string> allowed = {"topics",         "camera",        "imu_from_robot",
                                         "cam_from_robot", "path_height_m", "gravity_mps2",
                                         "time_offset_s",  "sigmas",        "std_devs",
                                         "observability",  "calibration",   "vehicle_width_m"};
  ROUGHLABEL_RETURN_IF_ERROR(CheckKeys(root, allowed, source, ""));
  Rig rig;
  const YAML::Node topics = root["topics"];
  if (!topics) return Status::Error(source + ": missing key `topics`");
  ROUGHLABEL_RETURN_IF_ERROR(CheckKeys(
      topics, {"imu", "odom", "image", "depth", "camera_info", "right_image", "right_camera_info"},
      source, "topics."));
  ROUGHLABEL_ASSIGN_OR_RETURN(rig.topics.imu,
                              Get<std::string>(topics, "imu", source, "topics.imu"));
  ROUGHLABEL_ASSIGN_OR_RETURN(rig.topics.odom,
                              Get<std::string>(topics, "odom", source, "topics.odom"));
  ROUGHLABEL_RETURN_IF_ERROR(
      GetOptional(topics, "image", source, "topics.image", &rig.topics.image));
  ROUGHLABEL_RETURN_IF_ERROR(
      GetOptional(topics, "depth", source, "topics.depth", &rig.topics.depth));
  ROUGHLABEL_RETURN_IF_ERROR(
      GetOptional(topics, "camera_info", source, "topics.camera_info", &rig.topics.camera_info));
  ROUGHLABEL_RETURN_IF_ERROR(
      GetOptional(topics, "right_image", source, "topics.right_image", &rig.topics.right_image));
  ROUGHLABEL_RETURN_IF_ERROR(GetOptional(topics, "right_camera_info", source,
                                         "topics.right_camera_info",
                                         &rig.topics.right_camera_info));
  if (rig.topics.right_image.empty() != rig.topics.right_camera_info.empty()) {
    return Status::Error(source +
                         ": `topics.right_image` and `topics.right_camera_info` go together "
                         "(stereo depth needs the right camera's P for the baseline); give both "
                         "or neither");
  }
  for (const auto& [key, topic] :
       {std::pair<const char*, const std::string*>{"topics.imu", &rig.topics.imu},
        {"topics.odom", &rig.topics.odom},
        {"topics.image", &rig.topics.image},
        {"topics.depth", &rig.topics.depth},
        {"topics.camera_info", &rig.topics.camera_info},
        {"topics.right_image", &rig.topics.right_image},
        {"topics.right_camera_info", &rig.topics.right_camera_info}}) {
    ROUGHLABEL_RETURN_IF_ERROR(CheckTopicName(*topic, source, key));
  }

  const YAML::Node camera = root["camera"];
  if (!camera) return Status::Error(source + ": missing key `camera`");
  ROUGHLABEL_RETURN_IF_ERROR(CheckKeys(
      camera, {"width", "height", "fx", "fy", "cx", "cy", "distortion_model", "distortion_coeffs"},
      source, "camera."));
  ROUGHLABEL_ASSIGN_OR_RETURN(rig.camera.width, Get<int>(camera, "width", source, "camera.width"));
  ROUGHLABEL_ASSIGN_OR_RETURN(rig.camera.height,
                              Get<int>(camera, "height", source, "camera.height"));
  if (rig.camera.width <= 0 || rig.camera.height <= 0) {
    return Status::Error(source + ": `camera.width` and `camera.height` must be positive");
  }
  ROUGHLABEL_RETURN_IF_ERROR(GetOptional(camera, "fx", source, "camera.fx", &rig.camera.fx));
  ROUGHLABEL_RETURN_IF_ERROR(GetOptional(camera, "fy", source, "camera.fy", &rig.camera.fy));
  ROUGHLABEL_RETURN_IF_ERROR(GetOptional(camera, "cx", source, "camera.cx", &rig.camera.cx));
  ROUGHLABEL_RETURN_IF_ERROR(GetOptional(camera, "cy", source, "camera.cy", &rig.camera.cy));
  ROUGHLABEL_RETURN_IF_ERROR(CheckCameraValues(rig.camera, source, /*kalibr=*/false));
  ROUGHLABEL_RETURN_IF_ERROR(GetLens(camera, source, "camera.", &rig));

  ROUGHLABEL_ASSIGN_OR_RETURN(rig.imu_from_robot, GetTransform(root, "imu_from_robot", source));
  ROUGHLABEL_ASSIGN_OR_RETURN(rig.cam_from_robot, GetTransform(root, "cam_from_robot", source));
  ROUGHLABEL_ASSIGN_OR_RETURN(rig.path_height_m,
                              Get<double>(root, "path_height_m", source, "path_height_m"));
  ROUGHLABEL_ASSIGN_OR_RETURN(rig.gravity_mps2,
                              Get<double>(root, "gravity_mps2", source, "gravity_mps2"));
  ROUGHLABEL_RETURN_IF_ERROR(
      GetOptional(root, "time_offset_s", source, "time_offset_s", &rig.time_offset_s));
  ROUGHLABEL_RETURN_IF_ERROR(
      CheckRange(rig.path_height_m, 0.0, 100.0, source, "path_height_m", "m"));
  if (root["vehicle_width_m"]) {
    ROUGHLABEL_ASSIGN_OR_RETURN(rig.vehicle_width_m,
                                Get<double>(root, "vehicle_width_m", source, "vehicle_width_m"));
    ROUGHLABEL_RETURN_IF_ERROR(CheckRange(rig.vehicle_width_m, 0.01, 10.0, source,
                                          "vehicle_width_m", "m (the wheel tracks' distance)"));
  }
  ROUGHLABEL_RETURN_IF_ERROR(
      CheckRange(rig.gravity_mps2, 1.0, 20.0, source, "gravity_mps2", "m/s^2 (e.g. 9.81)"));
  ROUGHLABEL_RETURN_IF_ERROR(CheckRange(rig.time_offset_s, -kMaxAbsTimeOffsetS, kMaxAbsTimeOffsetS,
                                        source, "time_offset_s", "s"));
  if (const YAML::Node sigmas = root["sigmas"]) {
    ROUGHLABEL_RETURN_IF_ERROR(
        CheckKeys(sigmas, {"rotation_rad", "translation_m", "time_offset_s"}, source, "sigmas."));
    ROUGHLABEL_RETURN_IF_ERROR(GetOptional(sigmas, "rotation_rad", source, "sigmas.rotation_rad",
                                           &rig.sigmas.rotation_rad));
    ROUGHLABEL_RETURN_IF_ERROR(GetOptional(sigmas, "translation_m", source, "sigmas.translation_m",
                                           &rig.sigmas.translation_m));
    ROUGHLABEL_RETURN_IF_ERROR(GetOptional(sigmas, "time_offset_s", source, "sigmas.time_offset_s",
                                           &rig.sigmas.time_offset_s));
    for (const auto& [name, v] :
         {std::pair<const char*, double>{"sigmas.rotation_rad", rig.sigmas.rotation_rad},
          {"sigmas.translation_m", rig.sigmas.translation_m},
          {"sigmas.time_offset_s", rig.sigmas.time_offset_s}}) {
      if (!(std::isfinite(v) && v > 0)) {
        return Status::Error(Where(source, name) + " is " + FormatNumber(v) +
                             ", must be a finite positive number (every `sigmas` value must "
                             "be positive)");
      }
    }
  }
  return rig;
}

}  // namespace

StatusOr<Rig> LoadRig(const std::string& path) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string text, ReadFile(path));
  return ParseRigYaml(text, path);
}

std::string RigToYaml(const Rig& rig) {
  std::ostringstream y;
  // An empty topic (no depth, say) is written as "" so that it reads back as empty.
  auto topic = [](const std::string& t) { return t.empty() ? std::string("\"\"") : t; };
  y << "topics: {imu: " << topic(rig.topics.imu) << ", odom: " << topic(rig.topics.odom)
    << ", image: " << topic(rig.topics.image) << ", depth: " << topic(rig.topics.depth)
    << ", camera_info: " << topic(rig.topics.camera_info);
  // Only with a stereo pair: rig files without one stay as they were.
  if (!rig.topics.right_image.empty()) {
    y << ",\n         right_image: " << rig.topics.right_image
      << ", right_camera_info: " << topic(rig.topics.right_camera_info);
  }
  y << "}\n";
  y << "camera: {width: " << rig.camera.width << ", height: " << rig.camera.height
    << ", fx: " << FormatNumber(rig.camera.fx) << ", fy: " << FormatNumber(rig.camera.fy)
    << ", cx: " << FormatNumber(rig.camera.cx) << ", cy: " << FormatNumber(rig.camera.cy);
  // Only when given: rig files without a lens stay as they were.
  if (!rig.distortion_model.empty() || !rig.distortion_coeffs.empty()) {
    y << ", distortion_model: "
      << (rig.distortion_model.empty() ? std::string("\"\"") : rig.distortion_model)
      << ", distortion_coeffs: [";
    for (size_t i = 0; i < rig.distortion_coeffs.size(); ++i) {
      y << (i ? ", " : "") << FormatNumber(rig.distortion_coeffs[i]);
    }
    y << "]";
  }
  y << "}\n";
  y << "imu_from_robot: " << FormatTransform(rig.imu_from_robot) << "\n";
  y << "cam_from_robot: " << FormatTransform(rig.cam_from_robot) << "\n";
  y << "path_height_m: " << FormatNumber(rig.path_height_m) << "\n";
  y << "gravity_mps2: " << FormatNumber(rig.gravity_mps2) << "\n";
  y << "time_offset_s: " << FormatNumber(rig.time_offset_s) << "\n";
  // Only when given: rig files without it stay as they were.
  if (rig.vehicle_width_m > 0.0) {
    y << "vehicle_width_m: " << FormatNumber(rig.vehicle_width_m) << "\n";
  }
  y << "sigmas: {rotation_rad: " << FormatNumber(rig.sigmas.rotation_rad)
    << ", translation_m: " << FormatNumber(rig.sigmas.translation_m)
    << ", time_offset_s: " << FormatNumber(rig.sigmas.time_offset_s) << "}\n";
  return y.str();
}

Status SaveRig(const Rig& rig, const std::string& path, const std::string& extra_yaml) {
  std::string text = RigToYaml(rig);
  if (!extra_yaml.empty()) text += extra_yaml + (extra_yaml.back() == '\n' ? "" : "\n");
  return WriteFileAtomic(path, text);
}

}  // namespace roughlabel::io
