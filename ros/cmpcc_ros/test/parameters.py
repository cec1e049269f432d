#!/usr/bin/env python3
"""Parameters: the authors' mpcParameters.yaml sets what it says (read back from ~effective/),
and an invalid value stops cmpcc_node at start with the parameter's name and value."""
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest


class Parameters(unittest.TestCase):
    def effective(self, name):
        deadline = time.time() + 20.0
        while time.time() < deadline:
            if rospy.has_param("/cmpcc_node/effective/" + name):
                return rospy.get_param("/cmpcc_node/effective/" + name)
            time.sleep(0.1)
        self.fail("no ~effective/" + name)

    def test_authors_file(self):
        self.assertEqual(self.effective("mpc/horizon"), 20)
        self.assertEqual(self.effective("mpc/progress_weight"), 0.005)
        self.assertEqual(self.effective("mpc/tube_constraints"), True)
        self.assertEqual(self.effective("mpc/velocity_limit"), [10.0, 10.0, 10.0])
        self.assertEqual(self.effective("mpc/acceleration_limit"), [10.0, 10.0, 10.0])
        self.assertEqual(self.effective("mpc/jerk_limit"), [8.0, 8.0, 8.0])
        self.assertEqual(self.effective("mpc/progress_rate_max"), 1.0)
        self.assertEqual(self.effective("mpc/progress_rate_min"), -0.1)
        self.assertEqual(self.effective("mpc/progress_acceleration_limit"), 20.0)
        self.assertEqual(self.effective("mpc/progress_jerk_limit"), 15.0)
        # A setting of ours next to the file: the solver's iteration cap.
        self.assertEqual(self.effective("solver/max_iterations"), 30)

    runs = 0

    def run_node(self, *arguments):
        # A node name per run: private parameters given as _name:=value stay on the server.
        Parameters.runs += 1
        node = os.path.join(os.environ["CMPCC_ROS_DEVEL"], "lib", "cmpcc_ros", "cmpcc_node")
        result = subprocess.run([node, "__name:=bad_node_%d" % Parameters.runs, *arguments],
                                capture_output=True, text=True, timeout=30)
        return result.returncode, result.stdout + result.stderr

    def test_invalid_values_stop_the_node_naming_them(self):
        code, output = self.run_node("_mpc/horizon:=0")
        self.assertEqual(code, 2, output)
        self.assertIn("~mpc/horizon", output)
        self.assertIn("0", output)
        code, output = self.run_node("_mpc/jerk_limit:=[1, 2]")
        self.assertEqual(code, 2, output)
        self.assertIn("~mpc/jerk_limit", output)
        code, output = self.run_node("_tick_source:=sometimes")
        self.assertEqual(code, 2, output)
        self.assertIn("sometimes", output)
        code, output = self.run_node("_mpc/horizon:=abc")
        self.assertEqual(code, 2, output)
        self.assertIn("~mpc/horizon", output)


if __name__ == "__main__":
    rospy.init_node("parameters_test")
    rostest.rosrun("cmpcc_ros", "parameters", Parameters, sys.argv)
