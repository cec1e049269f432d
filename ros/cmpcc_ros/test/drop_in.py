#!/usr/bin/env python3
"""A drop-in launch file wires cmpcc_node to the stack's topics: the node subscribes the odometry
topic the stack publishes and publishes the command on the topic the stack's controller reads
(~odom_topic, ~cmd_topic, resolved names), and it commands once odometry arrives there."""
import sys
import time
import unittest

import rosgraph
import rospy
import rostest
from nav_msgs.msg import Odometry
from quadrotor_msgs.msg import PositionCommand

import ros_test_support as support


class DropIn(unittest.TestCase):
    def test_topics(self):
        odom_topic = rospy.get_param("~odom_topic")
        cmd_topic = rospy.get_param("~cmd_topic")
        master = rosgraph.Master("/drop_in_test")
        deadline = time.time() + 20.0
        subscribed = published = False
        while time.time() < deadline and not (subscribed and published):
            publishers, subscribers, _ = master.getSystemState()
            subscribed = any(topic == odom_topic and any("cmpcc_node" in n for n in nodes)
                             for topic, nodes in subscribers)
            published = any(topic == cmd_topic and any("cmpcc_node" in n for n in nodes)
                            for topic, nodes in publishers)
            time.sleep(0.1)
        self.assertTrue(subscribed, "cmpcc_node does not subscribe " + odom_topic)
        self.assertTrue(published, "cmpcc_node does not publish " + cmd_topic)
        # Odometry on the stack's topic gives a hover command on the stack's command topic.
        received = []
        rospy.Subscriber(cmd_topic, PositionCommand, received.append)
        odometry = rospy.Publisher(odom_topic, Odometry, queue_size=10)
        rate = rospy.Rate(100)
        for _ in range(300):
            odometry.publish(support.odometry(rospy.get_rostime(), (1.0, 2.0, 1.5)))
            if len(received) >= 5:
                break
            rate.sleep()
        self.assertGreaterEqual(len(received), 5)
        self.assertEqual(received[-1].trajectory_flag, PositionCommand.TRAJECTORY_STATUS_EMPTY)
        self.assertAlmostEqual(received[-1].position.y, 2.0)


if __name__ == "__main__":
    rospy.init_node("drop_in_test")
    rostest.rosrun("cmpcc_ros", "drop_in", DropIn, sys.argv)
