cam0:
  T_cam_imu:
  - [0.0, -1.0, 0.0, 0.01]
  - [0.0, 0.0, -1.0, 0.02]
  - [1.0, 0.0, 0.0, 0.03]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  intrinsics: [600.0, 601.0, 511.5, 271.5]
  resolution: [1024, 544]
  rostopic: /camera/left/image_raw
  timeshift_cam_imu: -0.0125
