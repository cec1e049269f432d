"""Shared pieces of the rostests: the track, the corridor and message helpers."""
import math

import rospy
from decomp_ros_msgs.msg import Polyhedron, PolyhedronArray
from geometry_msgs.msg import Point, PoseStamped
from nav_msgs.msg import Odometry, Path

# 4 m along x in 4 s, rest to rest (smoothstep), 1 m up, inside the box below.
TRACK_LENGTH = 4.0
TRACK_DURATION = 4.0
HEIGHT = 1.0
BOX = ((-1.0, 5.0), (-1.0, 1.0), (0.0, 2.0))


def track_point(t, duration=TRACK_DURATION, length=TRACK_LENGTH):
    s = min(max(t / duration, 0.0), 1.0)
    return length * s * s * (3.0 - 2.0 * s), 0.0, HEIGHT


def reference_path(stamp, frame_id="world", count=41, duration=TRACK_DURATION, length=TRACK_LENGTH):
    path = Path()
    path.header.frame_id = frame_id
    path.header.stamp = stamp
    for i in range(count):
        t = duration * i / (count - 1)
        pose = PoseStamped()
        pose.header.frame_id = frame_id
        pose.header.stamp = stamp + rospy.Duration(t)
        pose.pose.position = Point(*track_point(t, duration, length))
        pose.pose.orientation.w = 1.0
        path.poses.append(pose)
    return path


def box_polyhedron(box):
    (x0, x1), (y0, y1), (z0, z1) = box
    polyhedron = Polyhedron()
    faces = [((x1, 0, 0), (1, 0, 0)), ((x0, 0, 0), (-1, 0, 0)), ((0, y1, 0), (0, 1, 0)),
             ((0, y0, 0), (0, -1, 0)), ((0, 0, z1), (0, 0, 1)), ((0, 0, z0), (0, 0, -1))]
    for point, normal in faces:
        polyhedron.points.append(Point(*point))
        polyhedron.normals.append(Point(*normal))
    return polyhedron


def corridor_message(boxes=(BOX,), frame_id="world"):
    array = PolyhedronArray()
    array.header.frame_id = frame_id
    array.polyhedrons = [box_polyhedron(box) for box in boxes]
    return array


def inside(box, point, tolerance=1e-9):
    return all(lo - tolerance <= value <= hi + tolerance for (lo, hi), value in zip(box, point))


def odometry(stamp, position, frame_id="world", velocity=(0.0, 0.0, 0.0)):
    message = Odometry()
    message.header.stamp = stamp
    message.header.frame_id = frame_id
    message.child_frame_id = "base_link"
    message.pose.pose.position = Point(*position)
    message.pose.pose.orientation.w = 1.0
    message.twist.twist.linear.x, message.twist.twist.linear.y, message.twist.twist.linear.z = velocity
    return message


def finite_command(command):
    values = [command.position.x, command.position.y, command.position.z, command.velocity.x,
              command.velocity.y, command.velocity.z, command.acceleration.x,
              command.acceleration.y, command.acceleration.z, command.yaw, command.yaw_dot]
    return all(math.isfinite(v) for v in values)
