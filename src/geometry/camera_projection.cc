#include "roughlabel/geometry/camera_projection.h"

namespace roughlabel::geometry {

Eigen::Isometry3d CamFromImu(const Eigen::Isometry3d& cam_from_robot,
                             const Eigen::Isometry3d& imu_from_robot) {
  return cam_from_robot * imu_from_robot.inverse();
}

Eigen::Vector4d ThesisEq44Transpose(const Eigen::Isometry3d& cam_from_robot,
                                    const Eigen::Isometry3d& imu_from_robot,
                                    const Eigen::Vector3d& x_imu) {
  // T_Novatel^IMU is the pose of the IMU in the robot (Novatel) frame: robot_from_imu.
  const Eigen::Matrix4d robot_from_imu = imu_from_robot.inverse().matrix();
  const Eigen::Vector4d x_h(x_imu.x(), x_imu.y(), x_imu.z(), 1.0);
  // The thesis names T_Novatel^Mult the camera's pose too, but uses it to map into the
  // camera frame; we follow its use (cam_from_robot) and change only the transpose.
  return cam_from_robot.matrix() * robot_from_imu.transpose() * x_h;
}

std::optional<PixelPoint> ProjectCameraPoint(const PinholeCamera& camera,
                                             const Eigen::Vector3d& x_cam) {
  if (!(x_cam.z() > 0.0)) return std::nullopt;
  const Eigen::Vector3d p = camera.Projection() * x_cam.homogeneous();
  if (!(p.z() > 0.0)) return std::nullopt;
  return PixelPoint{p.x() / p.z(), p.y() / p.z(), x_cam.z()};
}

std::optional<PixelPoint> ProjectRobotPoint(const PinholeCamera& camera,
                                            const Eigen::Isometry3d& cam_from_robot,
                                            const Eigen::Vector3d& x_robot) {
  return ProjectCameraPoint(camera, cam_from_robot * x_robot);
}

bool InImage(double u, double v, int width, int height) {
  return u >= -0.5 && u < width - 0.5 && v >= -0.5 && v < height - 0.5;
}

}  // namespace roughlabel::geometry
