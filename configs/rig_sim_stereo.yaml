# Rig of `roughlabel simulate --depth_output stereo`'s default vehicle (the truth; a
# session's rig_nominal.yaml is this rig perturbed). Camera 0.3 m ahead of and 0.1 m below
# the robot origin, pitched 12° down; the robot origin is 2 m above the ground (SPEC §1).
# Stereo variant (issue 18): `simulate --depth_output stereo` publishes the right camera
# (0.21 m along the left's x axis, --stereo_baseline_m) instead of a depth topic; `label --p2p`
# computes depth from the pair with SGBM (docs/labeler.md, "Stereo depth").
topics: {imu: /imu/data, odom: /odom, image: /camera/left/image_rect_color,
         depth: "", camera_info: /camera/left/camera_info,
         right_image: /camera/right/image_rect_color, right_camera_info: /camera/right/camera_info}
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
