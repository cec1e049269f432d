#!/usr/bin/env python3
"""Closed loop: cmpcc_sim_node and cmpcc_node fly a scenario over ROS in lock-step; the flight
agrees with `cmpcc fly` on the same scenario (its summary.json, ~fly_summary).

Tolerances, from the two loops: both run the same simulator (1 kHz) and the same controller on
the same odometry samples at the same ticks; over ROS the clock is the odometry stamp rounded to
whole nanoseconds, so each step's time differs from `cmpcc fly`'s by at most 0.5 ns. That moves
the plan by far less than a micrometre per step; chaotic growth over a 15 s flight is bounded here
at 1 mm in clearance and tracking error. The flight time is counted in command ticks (10 ms):
at most one tick apart. Corridor exits and completion are equal."""
import json
import sys
import threading
import unittest

import rospy
import rostest
from std_msgs.msg import String


class ClosedLoop(unittest.TestCase):
    def test_agrees_with_cmpcc_fly(self):
        received = []
        event = threading.Event()

        def on_summary(message):
            received.append(json.loads(message.data))
            event.set()

        rospy.Subscriber("sim_summary", String, on_summary)
        self.assertTrue(event.wait(timeout=float(rospy.get_param("~timeout", 240.0))),
                        "no sim_summary from cmpcc_sim_node")
        ros = received[0]
        with open(rospy.get_param("~fly_summary")) as handle:
            fly = json.load(handle)["cmpcc"]
        self.assertEqual(ros["missed_commands"], 0)
        self.assertEqual(ros["non_finite_commands"], 0)
        self.assertEqual(ros["completed"], fly["completed"])
        self.assertEqual(ros["reached_end"], fly["reached_end"])
        self.assertEqual(ros["corridor_exits"], fly["corridor_exits"])
        self.assertAlmostEqual(ros["flight_time_s"], fly["flight_time_s"], delta=0.0101)
        self.assertAlmostEqual(ros["min_clearance_m"], fly["min_clearance_m"], delta=1e-3)
        self.assertAlmostEqual(ros["max_tracking_error_m"], fly["max_tracking_error_m"], delta=1e-3)
        self.assertAlmostEqual(ros["rms_tracking_error_m"], fly["rms_tracking_error_m"], delta=1e-3)


if __name__ == "__main__":
    rospy.init_node("closed_loop_test")
    rostest.rosrun("cmpcc_ros", "closed_loop", ClosedLoop, sys.argv)
