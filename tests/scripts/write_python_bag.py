#!/usr/bin/python3
"""Writes a small bag with Python's rosbag (the ecosystem's reference writer) for the
interoperability test: 100 IMU messages at 100 Hz, 50 odometry at 50 Hz, 3 rgb8 images and a
CameraInfo. Usage: write_python_bag.py OUT.bag [bz2|lz4|none]"""
import sys

import rosbag
import rospy
from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image, Imu

out = sys.argv[1]
compression = sys.argv[2] if len(sys.argv) > 2 else "bz2"
with rosbag.Bag(out, "w", compression=compression) as bag:
    for i in range(100):
        m = Imu()
        m.header.stamp = rospy.Time.from_sec(10.0 + i * 0.01)
        m.linear_acceleration.z = 9.81 + 0.001 * i
        m.angular_velocity.z = 0.1
        bag.write("/imu/data", m, m.header.stamp)
    for i in range(50):
        o = Odometry()
        o.header.stamp = rospy.Time.from_sec(10.0 + i * 0.02)
        o.twist.twist.linear.x = 1.5
        bag.write("/odom", o, o.header.stamp)
        t = TwistStamped()
        t.header.stamp = o.header.stamp
        t.twist.linear.x = 2.5
        bag.write("/twist", t, t.header.stamp)
    info = CameraInfo()
    info.header.stamp = rospy.Time.from_sec(10.0)
    info.width, info.height = 8, 6
    info.K = [50, 0, 3.5, 0, 50, 2.5, 0, 0, 1]
    info.P = [50, 0, 3.5, 0, 0, 50, 2.5, 0, 0, 0, 1, 0]
    bag.write("/camera_info", info, info.header.stamp)
    for k in range(3):
        img = Image()
        img.header.stamp = rospy.Time.from_sec(10.0 + k * 0.1)
        img.width, img.height, img.encoding, img.step = 8, 6, "rgb8", 24
        img.data = bytes([(k * 40 + j) % 256 for j in range(6 * 24)])
        bag.write("/image", img, img.header.stamp)
