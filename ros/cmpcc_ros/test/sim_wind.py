#!/usr/bin/env python3
"""cmpcc_sim_node takes a wind from its topic at run time: published once the flight is under
way, it reaches the vehicle (the summary's largest wind is the one sent, on a scenario without
wind of its own) and changes the flight against the same flight without it."""
import json
import sys
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Vector3
from nav_msgs.msg import Odometry
from std_msgs.msg import String

WIND = (0.0, -4.0, 0.0)


class SimWind(unittest.TestCase):
    def test_wind_topic(self):
        summary = []
        done = threading.Event()
        flying = threading.Event()

        def on_summary(message):
            summary.append(json.loads(message.data))
            done.set()

        def on_odometry(message):
            if message.header.stamp.to_sec() > 2.0:
                flying.set()

        rospy.Subscriber("sim_summary", String, on_summary)
        rospy.Subscriber("odom", Odometry, on_odometry)
        wind = rospy.Publisher("wind", Vector3, queue_size=1, latch=True)
        self.assertTrue(flying.wait(timeout=120.0))
        wind.publish(Vector3(*WIND))
        self.assertTrue(done.wait(timeout=240.0))
        with open(rospy.get_param("~fly_summary")) as handle:
            calm = json.load(handle)["cmpcc"]
        ros = summary[0]
        self.assertAlmostEqual(ros["max_wind_mps"], 4.0, places=12)
        self.assertGreater(abs(ros["rms_tracking_error_m"] - calm["rms_tracking_error_m"]), 1e-4)
        self.assertEqual(ros["non_finite_commands"], 0)


if __name__ == "__main__":
    rospy.init_node("sim_wind_test")
    rostest.rosrun("cmpcc_ros", "sim_wind", SimWind, sys.argv)
