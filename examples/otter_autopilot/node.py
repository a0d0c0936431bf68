"""rclpy wrapper of the Otter heading-and-speed autopilot (control law in control_law.py).

    python3 examples/otter_autopilot/node.py --ros-args -p heading_deg:=45.0 -p speed_mps:=1.5 \
        -p use_sim_time:=true

Subscribes `odom` (nav_msgs/Odometry, ENU/FLU by default) and answers each sample with one
std_msgs/Float64MultiArray on `thrusters/cmd`: the shaft speeds (rad/s) of both propellers in
the vessel file's order (port, starboard), with the odometry's stamp in `layout.dim[0].label`
as `stamp=<sec>.<nanosec>`. One message sets both propellers at once (two Float64 topics could
straddle a tick), and the stamp lets the simulator's lockstep mode know tick k is answered.
Parameters: heading_deg (NED, clockwise from North), speed_mps, frames (`enu` or `ned`, as
the simulator publishes).
"""

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from nav_msgs.msg import Odometry  # noqa: E402
from rcl_interfaces.msg import SetParametersResult  # noqa: E402
from rclpy.node import Node  # noqa: E402
from std_msgs.msg import Float64MultiArray, MultiArrayDimension  # noqa: E402

import marine_frames  # noqa: E402
from ros_main import spin_until_signal  # noqa: E402
from otter_autopilot.control_law import HeadingSpeedAutopilot  # noqa: E402


class OtterAutopilotNode(Node):
    def __init__(self):
        super().__init__("otter_autopilot")
        self.declare_parameter("heading_deg", 0.0)
        self.declare_parameter("speed_mps", 1.0)
        self.declare_parameter("frames", "enu")
        self.law = HeadingSpeedAutopilot()
        self._apply_setpoint()
        self.add_on_set_parameters_callback(self._on_params)
        self.pub = self.create_publisher(Float64MultiArray, "thrusters/cmd", 10)
        self.to_ned = (
            marine_frames.state_from_ned_frd
            if self.get_parameter("frames").value == "ned"
            else marine_frames.state_from_enu_flu
        )
        self.create_subscription(Odometry, "odom", self._on_odom, 10)

    def _apply_setpoint(self):
        self.law.set_setpoint(
            math.radians(self.get_parameter("heading_deg").value), self.get_parameter("speed_mps").value
        )

    def _on_params(self, params):
        for p in params:
            if p.name == "heading_deg":
                self.law.set_setpoint(math.radians(p.value), self.law.u_d_mps)
            elif p.name == "speed_mps":
                self.law.set_setpoint(self.law.psi_d_rad, p.value)
        return SetParametersResult(successful=True)

    def _on_odom(self, msg):
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
        x = self.to_ned((p.x, p.y, p.z), (q.x, q.y, q.z, q.w), (lin.x, lin.y, lin.z), (ang.x, ang.y, ang.z))
        t_s = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        out = self.law.update(t_s, x.psi_rad, x.r_radps, x.u_mps)
        cmd = Float64MultiArray()
        stamp = msg.header.stamp
        cmd.layout.dim = [MultiArrayDimension(label=f"stamp={stamp.sec}.{stamp.nanosec:09d}", size=2, stride=2)]
        cmd.data = [float(n) for n in out.shaft_speed_radps]
        self.pub.publish(cmd)


def main():
    spin_until_signal(OtterAutopilotNode)


if __name__ == "__main__":
    main()
