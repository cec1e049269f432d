#!/usr/bin/env python3
"""Faults over ROS, in a perfect-tracking loop (the odometry is the last command): odometry in
another frame, odometry that stops for 0.5 s and resumes, NaN odometry, malformed paths, a reference swap, a corridor that
excludes the vehicle. Each time the status says what happened, the commands stay finite and
the node flies its own plans again afterwards."""
import math
import sys
import threading
import unittest

import rospy
import rostest
from cmpcc_ros.msg import ControllerStatus
from decomp_ros_msgs.msg import PolyhedronArray
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry, Path
from quadrotor_msgs.msg import PositionCommand

import ros_test_support as support

DURATION = 14.0  # s of track: 12 m
LENGTH = 12.0
BOX = ((-1.0, 13.0), (-1.0, 1.0), (0.0, 2.0))
FAR_BOX = ((20.0, 22.0), (-1.0, 1.0), (0.0, 2.0))


class Faults(unittest.TestCase):
    def test_faults(self):
        lock = threading.Lock()
        commands = []
        statuses = []

        def on_command(message):
            with lock:
                commands.append(message)

        def on_status(message):
            with lock:
                statuses.append(message)

        rospy.Subscriber("position_cmd", PositionCommand, on_command, queue_size=1000)
        rospy.Subscriber("cmpcc_status", ControllerStatus, on_status, queue_size=1000)
        odometry = rospy.Publisher("odom", Odometry, queue_size=10)
        reference = rospy.Publisher("reference", Path, queue_size=5)
        corridor = rospy.Publisher("corridor", PolyhedronArray, queue_size=5)
        rospy.sleep(1.0)  # connections
        rate = rospy.Rate(100)
        begin = rospy.get_rostime()
        position = support.track_point(0.0, DURATION, LENGTH)
        velocity = (0.0, 0.0, 0.0)
        phase_marks = {}

        def status_since(mark):
            with lock:
                return [s for s in statuses if s.header.stamp >= mark]

        done = set()
        while not rospy.is_shutdown():
            now = rospy.get_rostime()
            elapsed = (now - begin).to_sec()
            with lock:
                if commands and commands[-1].trajectory_flag != PositionCommand.TRAJECTORY_STATUS_EMPTY:
                    # Where the command's motion puts the vehicle now (a command that has not
                    # arrived yet must not freeze the odometry).
                    last = commands[-1]
                    ahead = max(0.0, (now - last.header.stamp).to_sec())
                    velocity = (last.velocity.x, last.velocity.y, last.velocity.z)
                    position = (last.position.x + velocity[0] * ahead,
                                last.position.y + velocity[1] * ahead,
                                last.position.z + velocity[2] * ahead)
            dropout = 3.0 <= elapsed < 3.5
            if not dropout:
                if 2.0 <= elapsed < 2.05:
                    # Odometry in another frame: dropped before the controller.
                    odometry.publish(support.odometry(now, position, frame_id="map", velocity=velocity))
                elif 4.5 <= elapsed < 4.65:
                    # 150 ms of NaN: the 20 Hz planner sees at least two of them.
                    phase_marks.setdefault("nan", now)
                    odometry.publish(support.odometry(now, (math.nan, 0.0, 1.0)))
                else:
                    odometry.publish(support.odometry(now, position, velocity=velocity))
            elif "dropout" not in phase_marks:
                phase_marks["dropout"] = now
            if elapsed > 0.5 and "inputs" not in done:
                done.add("inputs")
                reference.publish(support.reference_path(now, duration=DURATION, length=LENGTH))
                corridor.publish(support.corridor_message((BOX,)))
            if elapsed > 5.5 and "empty_path" not in done:
                done.add("empty_path")
                phase_marks["malformed"] = now
                empty = Path()
                empty.header.frame_id = "world"
                reference.publish(empty)
            if elapsed > 5.8 and "backwards_path" not in done:
                done.add("backwards_path")
                backwards = support.reference_path(now, duration=DURATION, length=LENGTH)
                backwards.poses[5].header.stamp = backwards.poses[4].header.stamp
                reference.publish(backwards)
            if elapsed > 6.5 and "swap" not in done:
                done.add("swap")
                phase_marks["swap"] = now
                # The same track re-planned from its start: 61 poses instead of 41.
                reference.publish(support.reference_path(begin + rospy.Duration(0.5), count=61,
                                                         duration=DURATION, length=LENGTH))
            if elapsed > 8.0 and "far" not in done:
                done.add("far")
                phase_marks["far"] = now
                corridor.publish(support.corridor_message((FAR_BOX,)))
            if elapsed > 9.0 and "back" not in done:
                done.add("back")
                phase_marks["back"] = now
                corridor.publish(support.corridor_message((BOX,)))
            if elapsed > 12.0:
                break
            rate.sleep()

        with lock:
            all_commands = list(commands)
            all_statuses = list(statuses)
        self.assertGreater(len(all_commands), 1000)
        self.assertTrue(all(support.finite_command(c) for c in all_commands))
        # Commands kept streaming through the odometry dropout (the timer does not wait for it).
        dropout_start = phase_marks["dropout"].to_sec()
        during = [c for c in all_commands if dropout_start + 0.05 < c.header.stamp.to_sec() < dropout_start + 0.45]
        self.assertGreater(len(during), 30)
        reasons = {s.reason for s in all_statuses}
        self.assertTrue(any("not new" in r for r in reasons), reasons)      # the dropout: stale
        self.assertTrue(any("not finite" in r for r in reasons), reasons)   # the NaN sample
        self.assertTrue(any("malformed reference" in r for r in reasons), reasons)
        self.assertTrue(any("another frame" in r for r in reasons), reasons)
        final = all_statuses[-1]
        self.assertEqual(final.inputs_refused, 2)
        self.assertEqual(final.references_received, 2)  # the first and the swap
        self.assertEqual(final.corridors_received, 3)
        self.assertGreaterEqual(final.rejected_estimates, 2)
        self.assertGreaterEqual(final.odometry_rejected, 4)  # 50 ms of the wrong frame at 100 Hz
        # Recovered: after the dropout, after the NaN sample and at the end, the node flies its
        # own solves again.
        for mark in ("dropout", "nan"):
            after = [s for s in all_statuses if s.header.stamp.to_sec() > phase_marks[mark].to_sec() + 0.7]
            self.assertTrue(any(s.state == "flying" for s in after[:20]), mark)
        # At the end (the vehicle still on the track): its own solves, but for a stale step when
        # this test's 100 Hz loop is late on a loaded machine.
        tail = [s for s in all_statuses if s.header.stamp.to_sec() > phase_marks["back"].to_sec() + 1.0]
        flying = [s for s in tail if s.state == "flying"]
        self.assertGreaterEqual(len(flying), 0.8 * len(tail), [(s.state, s.reason) for s in tail])
        self.assertEqual(final.stops, 0)
        # The swap does not jump the command: one tick moves it by speed x 10 ms (< 1.5 m/s here).
        swap = phase_marks["swap"].to_sec()
        around = [c for c in all_commands if swap - 0.5 < c.header.stamp.to_sec() < swap + 0.5]
        steps = [math.dist((a.position.x, a.position.y, a.position.z), (b.position.x, b.position.y, b.position.z))
                 for a, b in zip(around, around[1:])]
        self.assertLess(max(steps), 0.05)


if __name__ == "__main__":
    rospy.init_node("faults_test")
    rostest.rosrun("cmpcc_ros", "faults", Faults, sys.argv)
