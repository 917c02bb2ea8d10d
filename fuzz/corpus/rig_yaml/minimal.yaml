topics: {imu: /imu, odom: /odom}
camera: {width: 640, height: 480}
imu_from_robot: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
cam_from_robot: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
path_height_m: 1.5
gravity_mps2: 9.81
