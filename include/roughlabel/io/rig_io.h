// Rig files (SPEC §2): our YAML, and Kalibr's camchain-imucam.yaml.
#pragma once

#include <string>

#include "roughlabel/core/rig.h"
#include "roughlabel/core/status.h"

namespace roughlabel::io {

// Loads a rig YAML. Every key of SPEC §2 is required except `sigmas` and `time_offset_s`
// (defaults) and `camera` fx..cy (0 = take them from CameraInfo); an unknown key is an
// error naming it. A file with `cam0: {T_cam_imu: ...}` is read as Kalibr's camchain:
// cam_from_imu = T_cam_imu, time_offset_s = timeshift_cam_imu, intrinsics from
// `intrinsics: [fu, fv, pu, pv]` and `resolution`; the robot frame is taken to be the IMU
// frame (imu_from_robot = identity) unless the file is our own format.
StatusOr<Rig> LoadRig(const std::string& path);
StatusOr<Rig> ParseRigYaml(const std::string& yaml_text, const std::string& source_name);

// The rig as YAML with every key (a "resolved" rig), transforms as 16 row-major numbers.
std::string RigToYaml(const Rig& rig);
// Writes RigToYaml(rig) + `extra_yaml` atomically.
Status SaveRig(const Rig& rig, const std::string& path, const std::string& extra_yaml = "");

// 16 row-major numbers <-> transform; an error if the rotation block is not orthonormal
// (tolerance 1e-6) or the last row is not 0 0 0 1.
StatusOr<Eigen::Isometry3d> TransformFromRowMajor(const std::vector<double>& values,
                                                  const std::string& key);
std::vector<double> RowMajorFromTransform(const Eigen::Isometry3d& transform);

}  // namespace roughlabel::io
