# Rig for the real Clearpath Jackal bag (tests/data/jackal_imu_odom.bag). The IMU reports in
# base_link, which we take as the robot frame. The bag has no camera: the camera block and
# cam_from_robot describe a nominal forward camera 0.25 m above base_link, looking ahead.
topics: {imu: /imu/data, odom: /jackal_velocity_controller/odom, image: /camera/image_raw,
         depth: /camera/depth, camera_info: /camera/camera_info}
camera: {width: 640, height: 480, fx: 400, fy: 400, cx: 319.5, cy: 239.5}
imu_from_robot: [1, 0, 0, 0,
                 0, 1, 0, 0,
                 0, 0, 1, 0,
                 0, 0, 0, 1]
cam_from_robot: [0, -1, 0, 0,
                 0, 0, -1, 0.25,
                 1, 0, 0, 0,
                 0, 0, 0, 1]
path_height_m: 0.06
gravity_mps2: 9.81
time_offset_s: 0.0
sigmas: {rotation_rad: 0.03, translation_m: 0.05, time_offset_s: 0.05}
