#!/usr/bin/env python3
"""Open loop: odometry at 100 Hz, a Path and a corridor in; position_cmd out at 100 Hz, finite,
inside the corridor, READY only after the first plan, with the so3 controller's MD5."""
import sys
import threading
import unittest

import rospy
import rostest
from cmpcc_ros.msg import ControllerStatus
from decomp_ros_msgs.msg import PolyhedronArray
from nav_msgs.msg import Odometry, Path
from quadrotor_msgs.msg import PositionCommand

import ros_test_support as support

SO3_MD5 = "4712f0609ca29a79af79a35ca3e3967a"
PX4CTRL_MD5 = "2809eb0c779bbce5b8d66b95a05bd27b"
WINDOW = 10.0  # s of commands counted


class OpenLoop(unittest.TestCase):
    def test_commands(self):
        lock = threading.Lock()
        commands = []
        first_plan = []
        wire_md5 = []

        def on_command(message):
            with lock:
                commands.append((rospy.get_rostime(), message))

        def on_status(message):
            with lock:
                if message.steps >= 1 and message.state in ("flying", "fallback") and not first_plan:
                    first_plan.append(rospy.get_rostime())

        def on_any(message):
            wire_md5.append(message._connection_header["md5sum"])

        rospy.Subscriber("position_cmd", PositionCommand, on_command, queue_size=1000)
        rospy.Subscriber("position_cmd", rospy.AnyMsg, on_any, queue_size=1)
        rospy.Subscriber("cmpcc_status", ControllerStatus, on_status, queue_size=100)
        odometry = rospy.Publisher("odom", Odometry, queue_size=10)
        reference = rospy.Publisher("reference", Path, queue_size=1, latch=True)
        corridor = rospy.Publisher("corridor", PolyhedronArray, queue_size=1, latch=True)
        start = support.track_point(0.0)
        rate = rospy.Rate(100)
        # Odometry first: the node hovers (flag EMPTY) until the path and the corridor arrive.
        begin = rospy.get_rostime()
        sent_inputs = False
        while not rospy.is_shutdown():
            now = rospy.get_rostime()
            odometry.publish(support.odometry(now, start))
            if not sent_inputs and (now - begin).to_sec() > 1.0:
                reference.publish(support.reference_path(now))
                corridor.publish(support.corridor_message())
                sent_inputs = True
            with lock:
                first_command = commands[0][0] if commands else None
            if first_command is not None and (now - first_command).to_sec() > WINDOW + 0.5:
                break
            rate.sleep()
        with lock:
            window = [(t, m) for t, m in commands if (t - commands[0][0]).to_sec() < WINDOW]
            plan_time = first_plan[0] if first_plan else None
        self.assertGreaterEqual(len(window), 0.9 * 100 * WINDOW, "commands in 10 s")
        self.assertIsNotNone(plan_time, "no planner step reported on cmpcc_status")
        self.assertEqual(set(wire_md5), {SO3_MD5})
        self.assertEqual(PositionCommand._md5sum, SO3_MD5)
        flags = [m.trajectory_flag for _, m in window]
        self.assertEqual(flags[0], PositionCommand.TRAJECTORY_STATUS_EMPTY)
        ready = [i for i, f in enumerate(flags) if f == PositionCommand.TRAJECTORY_STATUS_READY]
        self.assertGreater(len(ready), 500)
        # READY from the first plan on, never EMPTY again, never before the first plan.
        self.assertTrue(all(f != PositionCommand.TRAJECTORY_STATUS_EMPTY for f in flags[ready[0]:]))
        for t, m in window:
            self.assertTrue(support.finite_command(m))
            if m.trajectory_flag == PositionCommand.TRAJECTORY_STATUS_READY:
                self.assertGreaterEqual(m.header.stamp.to_sec(), plan_time.to_sec() - 0.02)
                position = (m.position.x, m.position.y, m.position.z)
                self.assertTrue(support.inside(support.BOX, position), position)
            else:
                # The hover before the plan is where the vehicle was first measured, at rest.
                self.assertAlmostEqual(m.position.x, start[0], places=9)
                self.assertEqual((m.velocity.x, m.velocity.y, m.velocity.z), (0.0, 0.0, 0.0))


if __name__ == "__main__":
    rospy.init_node("open_loop_test")
    rostest.rosrun("cmpcc_ros", "open_loop", OpenLoop, sys.argv)
