"""rclpy wrapper of the REMUS 100 depth-and-heading autopilot (control law in control_law.py).

    python3 examples/remus_autopilot/node.py --ros-args -r __ns:=/remus -p depth_m:=15.0 \
        -p heading_deg:=90.0 -p use_sim_time:=true

Subscribes `odom` (nav_msgs/Odometry, ENU/FLU by default) and answers each sample with one
std_msgs/Float64MultiArray on `fins/cmd`: the deflections (rad) of the rudder and the stern
planes, in the vessel file's order, with the odometry's stamp in `layout.dim[0].label` as
`stamp=<sec>.<nanosec>` (so lockstep knows the tick is answered). The propeller speed is the
scenario's. Parameters: depth_m, heading_deg (NED, clockwise from North), frames (`enu` or
`ned`, as the simulator publishes).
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
from remus_autopilot.control_law import DepthHeadingAutopilot  # noqa: E402


class RemusAutopilotNode(Node):
    def __init__(self):
        super().__init__("remus_autopilot")
        self.declare_parameter("depth_m", 10.0)
        self.declare_parameter("heading_deg", 0.0)
        self.declare_parameter("frames", "enu")
        self.law = DepthHeadingAutopilot()
        self.law.set_setpoint(self.get_parameter("depth_m").value,
                              math.radians(self.get_parameter("heading_deg").value))
        self.add_on_set_parameters_callback(self._on_params)
        self.pub = self.create_publisher(Float64MultiArray, "fins/cmd", 10)
        self.to_ned = (
            marine_frames.state6_from_ned_frd
            if self.get_parameter("frames").value == "ned"
            else marine_frames.state6_from_enu_flu
        )
        self.create_subscription(Odometry, "odom", self._on_odom, 10)

    def _on_params(self, params):
        for p in params:
            if p.name == "depth_m":
                self.law.set_setpoint(p.value, self.law.psi_d_rad)
            elif p.name == "heading_deg":
                self.law.set_setpoint(self.law.z_d_m, math.radians(p.value))
        return SetParametersResult(successful=True)

    def _on_odom(self, msg):
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
        x = self.to_ned((p.x, p.y, p.z), (q.x, q.y, q.z, q.w), (lin.x, lin.y, lin.z), (ang.x, ang.y, ang.z))
        t_s = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        out = self.law.update(t_s, x.down_m, x.theta_rad, x.q_radps, x.horizontal.psi_rad, x.horizontal.r_radps)
        cmd = Float64MultiArray()
        stamp = msg.header.stamp
        cmd.layout.dim = [MultiArrayDimension(label=f"stamp={stamp.sec}.{stamp.nanosec:09d}", size=2, stride=2)]
        cmd.data = [float(out.rudder_rad), float(out.stern_planes_rad)]
        self.pub.publish(cmd)


def main():
    spin_until_signal(RemusAutopilotNode)


if __name__ == "__main__":
    main()
