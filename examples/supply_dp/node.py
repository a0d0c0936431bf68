"""rclpy wrapper of the supply vessel's DP controller (control law in control_law.py).

    python3 examples/supply_dp/node.py --ros-args -p north_m:=0.0 -p east_m:=0.0 \
        -p heading_deg:=0.0 -p use_sim_time:=true

Subscribes `odom` (nav_msgs/Odometry) and `wrench/wind` (geometry_msgs/WrenchStamped, the
measured wind load in the body frame), and answers each odometry sample with one
geometry_msgs/WrenchStamped on `cmd_wrench_stamped` (body frame, FLU by default) carrying the
odometry's stamp, so the simulator's lockstep mode knows the tick is answered.
Parameters: north_m, east_m, heading_deg (NED setpoint), wind_feed_forward, frames (`enu`|`ned`).
"""

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from geometry_msgs.msg import WrenchStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rcl_interfaces.msg import SetParametersResult  # noqa: E402
from rclpy.node import Node  # noqa: E402

import marine_frames  # noqa: E402
from ros_main import spin_until_signal  # noqa: E402
from supply_dp.control_law import DpController, DpTuning  # noqa: E402


class SupplyDpNode(Node):
    def __init__(self):
        super().__init__("supply_dp")
        for name, default in (("north_m", 0.0), ("east_m", 0.0), ("heading_deg", 0.0)):
            self.declare_parameter(name, default)
        self.declare_parameter("wind_feed_forward", True)
        self.declare_parameter("frames", "enu")
        self.ned = self.get_parameter("frames").value == "ned"
        self.law = DpController(tuning=DpTuning(wind_feed_forward=self.get_parameter("wind_feed_forward").value))
        self._apply_setpoint({})
        self.add_on_set_parameters_callback(self._on_params)
        # Odometry and wind of one tick are paired by stamp, so that the answer to tick k
        # uses tick k's wind whatever order they arrive in (deterministic in lockstep).
        self.odom_by_stamp, self.wind_by_stamp = {}, {}
        self.pub = self.create_publisher(WrenchStamped, "cmd_wrench_stamped", 10)
        self.create_subscription(WrenchStamped, "wrench/wind", self._on_wind, 10)
        self.create_subscription(Odometry, "odom", self._on_odom, 10)

    def _apply_setpoint(self, new):
        v = {n: new.get(n, self.get_parameter(n).value) for n in ("north_m", "east_m", "heading_deg")}
        self.law.set_setpoint(v["north_m"], v["east_m"], math.radians(v["heading_deg"]))

    def _on_params(self, params):
        self._apply_setpoint({p.name: p.value for p in params})
        return SetParametersResult(successful=True)

    @staticmethod
    def _key(msg):
        return (msg.header.stamp.sec, msg.header.stamp.nanosec)

    def _on_wind(self, msg):
        f, t = msg.wrench.force, msg.wrench.torque
        if not self.ned:
            (fx, fy, _), (_, _, tz) = marine_frames.frd_to_flu((f.x, f.y, f.z), (t.x, t.y, t.z))
        else:
            fx, fy, tz = f.x, f.y, t.z
        self.wind_by_stamp[self._key(msg)] = (fx, fy, tz)
        self._answer(self._key(msg))

    def _on_odom(self, msg):
        self.odom_by_stamp[self._key(msg)] = msg
        self._answer(self._key(msg))

    def _answer(self, key):
        if key not in self.odom_by_stamp or key not in self.wind_by_stamp:
            return
        msg, tau_wind = self.odom_by_stamp.pop(key), self.wind_by_stamp.pop(key)
        for table in (self.odom_by_stamp, self.wind_by_stamp):
            for old in [k for k in table if k < key]:
                del table[old]
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
        conv = marine_frames.state_from_ned_frd if self.ned else marine_frames.state_from_enu_flu
        x = conv((p.x, p.y, p.z), (q.x, q.y, q.z, q.w), (lin.x, lin.y, lin.z), (ang.x, ang.y, ang.z))
        t_s = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        out = self.law.update(
            t_s, (x.north_m, x.east_m, x.psi_rad), (x.u_mps, x.v_mps, x.r_radps), tau_wind
        )
        X, Y, N = out.tau_body
        if self.ned:
            force, torque = (X, Y, 0.0), (0.0, 0.0, N)
        else:
            force, torque = marine_frames.frd_to_flu((X, Y, 0.0), (0.0, 0.0, N))
        cmd = WrenchStamped()
        cmd.header.stamp = msg.header.stamp
        cmd.header.frame_id = msg.child_frame_id
        cmd.wrench.force.x, cmd.wrench.force.y, cmd.wrench.force.z = force
        cmd.wrench.torque.x, cmd.wrench.torque.y, cmd.wrench.torque.z = torque
        self.pub.publish(cmd)


def main():
    spin_until_signal(SupplyDpNode)


if __name__ == "__main__":
    main()
