"""A first rclpy node against the simulator: drive the Otter of the default scenario in a turn
and print what it does.

    target/release/vessel-sim                       # the default scenario, in another terminal
    python3 examples/first_run.py [--port 100] [--starboard 80] [--duration 20]

It publishes both shaft speeds (rad/s, the vessel file's order: port, starboard) on
`thrusters/cmd` at 10 Hz (the simulator's watchdog stops the propellers when no command came
for a second), reads `odom` (nav_msgs/Odometry: pose in the world frame, ENU by REP 103;
twist in the body frame, FLU) and `/diagnostics` (the simulation loop's status), and prints
once a second: the simulation time, the position north and east, the heading (clockwise from
North), the surge speed and the loop's real-time factor. After `--duration` seconds of
simulation time it stops the propellers and exits. Arguments after `--ros-args` are rclpy's
(e.g. `-r __ns:=/otter` for a simulator run in that namespace).
"""

import argparse
import math
import sys

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from std_msgs.msg import Float64MultiArray


def heading_deg(q):
    """Heading clockwise from North (NED yaw) of an ENU/FLU orientation quaternion."""
    yaw_enu = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    return math.degrees(math.pi / 2.0 - yaw_enu) % 360.0


class FirstRun(Node):
    def __init__(self, port_rad_s, starboard_rad_s, duration_s):
        super().__init__("first_run")
        self.speeds = [port_rad_s, starboard_rad_s]
        self.duration_s = duration_s
        self.odom = None
        self.start_s = None
        self.last_print_s = None
        self.rtf = "?"
        self.done = False
        self.cmd = self.create_publisher(Float64MultiArray, "thrusters/cmd", 10)
        self.create_subscription(Odometry, "odom", self.on_odom, 10)
        self.create_subscription(DiagnosticArray, "/diagnostics", self.on_diagnostics, 10)
        self.create_timer(0.1, self.send)

    def send(self):
        self.cmd.publish(Float64MultiArray(data=[0.0, 0.0] if self.done else self.speeds))

    def on_diagnostics(self, msg):
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if "real_time_factor" in values:
                self.rtf = values["real_time_factor"]

    def on_odom(self, msg):
        t = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        if self.start_s is None:
            self.start_s = t
        if self.last_print_s is None or t - self.last_print_s >= 1.0:
            self.last_print_s = t
            p = msg.pose.pose.position
            print(f"t = {t - self.start_s:5.1f} s  north {p.y:7.2f} m  east {p.x:7.2f} m  "
                  f"heading {heading_deg(msg.pose.pose.orientation):5.1f} deg  "
                  f"surge {msg.twist.twist.linear.x:5.2f} m/s  real-time factor {self.rtf}", flush=True)
        if t - self.start_s >= self.duration_s:
            self.done = True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--port", type=float, default=100.0, help="port shaft speed, rad/s")
    ap.add_argument("--starboard", type=float, default=80.0, help="starboard shaft speed, rad/s")
    ap.add_argument("--duration", type=float, default=20.0, help="seconds of simulation time")
    args = ap.parse_args(rclpy.utilities.remove_ros_args(sys.argv)[1:])
    rclpy.init(args=sys.argv)
    node = FirstRun(args.port, args.starboard, args.duration)
    try:
        while rclpy.ok() and not node.done:
            rclpy.spin_once(node, timeout_sec=0.1)
        for _ in range(3):  # the propellers stopped: a few zero commands, given time to go out
            node.send()
            rclpy.spin_once(node, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
