# Rig of `roughlabel simulate`'s default vehicle (the truth; a session's rig_nominal.yaml is
# this rig perturbed). Camera 0.3 m ahead of and 0.1 m below the robot origin, pitched 12°
# down; the robot origin is 2 m above the ground (the thesis's Novatel frame, SPEC §1).
topics: {imu: /imu/data, odom: /odom, image: /camera/left/image_rect_color,
         depth: /camera/depth, camera_info: /camera/left/camera_info}
camera: {width: 1024, height: 544, fx: 600, fy: 600, cx: 511.5, cy: 271.5}
imu_from_robot: [1, 0, 0, 0,
                 0, 1, 0, 0,
                 0, 0, 1, 0,
                 0, 0, 0, 1]
cam_from_robot: [0, -1, 0, 0,
                 -0.207911691, 0, -0.978147601, -0.0354412528,
                 0.978147601, 0, -0.207911691, -0.314235449,
                 0, 0, 0, 1]
path_height_m: 2.0
gravity_mps2: 9.81
time_offset_s: 0.0
sigmas: {rotation_rad: 0.03, translation_m: 0.05, time_offset_s: 0.05}
