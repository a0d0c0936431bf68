"""rclpy wrapper of the REMUS 100 depth-and-heading autopilot (control law in control_law.py).

    python3 examples/remus_autopilot/node.py --ros-args -r __ns:=/remus -p depth_m:=15.0 \
        -p heading_deg:=90.0 -p use_sim_time:=true [-p use_sensors:=true]

Answers each tick with one std_msgs/Float64MultiArray on `fins/cmd`: the deflections (rad) of
the rudder and the stern planes, in the vessel file's order, with the tick's stamp in
`layout.dim[0].label` as `stamp=<sec>.<nanosec>` (so lockstep knows the tick is answered). The
propeller speed is the scenario's.

State, by `use_sensors`:
- false (default): the ground truth, `odom` (nav_msgs/Odometry); each sample is a tick.
- true: the vehicle's own sensors (sensor_estimation.DepthImu): depth of CO from
  `sensors/depth/pressure` (sensor_msgs/FluidPressure, (p - p_atm) / (rho g) less the
  sensor's lever arm at the AHRS pitch and roll), attitude from the AHRS orientation and rates
  from the gyro of `sensors/imu/imu`. Each `/clock` message is a tick, answered with the
  samples stamped before the previous tick less sensor_latency_s (sensor_estimation.TickGate),
  so a lockstep run is deterministic; the estimate goes on `estimate` (nav_msgs/Odometry: depth as
  position z, orientation, angular rates). Until the first IMU and pressure samples the fins
  stay neutral.
Parameters: depth_m, heading_deg (NED, clockwise from North), frames (`enu` or `ned`, as the
simulator publishes), use_sensors, depth_sensor_m (the pressure port's lever arm from CO,
FRD, m), water_density_kgpm3, gravity_mps2, atmospheric_pressure_pa, sensor_latency_s (the
largest `latency_s` of those sensors in the scenario; the catalogue's: 0).
"""

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from nav_msgs.msg import Odometry  # noqa: E402
from rcl_interfaces.msg import SetParametersResult  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import FluidPressure, Imu  # noqa: E402
from std_msgs.msg import Float64MultiArray, MultiArrayDimension  # noqa: E402

import marine_frames  # noqa: E402
import sensor_estimation  # noqa: E402
from ros_main import spin_until_signal  # noqa: E402
from remus_autopilot.control_law import DepthHeadingAutopilot  # noqa: E402


def seconds(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


def nanoseconds(stamp):
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class RemusAutopilotNode(Node):
    def __init__(self):
        super().__init__("remus_autopilot")
        self.declare_parameter("depth_m", 10.0)
        self.declare_parameter("heading_deg", 0.0)
        self.declare_parameter("frames", "enu")
        self.declare_parameter("use_sensors", False)
        self.declare_parameter("depth_sensor_m", [-0.3, 0.0, 0.05])
        self.declare_parameter("water_density_kgpm3", 1026.0)
        self.declare_parameter("gravity_mps2", 9.81)
        self.declare_parameter("atmospheric_pressure_pa", sensor_estimation.STANDARD_ATMOSPHERE_PA)
        self.declare_parameter("sensor_latency_s", 0.0)
        self.law = DepthHeadingAutopilot()
        self.law.set_setpoint(self.get_parameter("depth_m").value,
                              math.radians(self.get_parameter("heading_deg").value))
        self.add_on_set_parameters_callback(self._on_params)
        self.pub = self.create_publisher(Float64MultiArray, "fins/cmd", 10)
        self.ned = self.get_parameter("frames").value == "ned"
        self.to_ned = marine_frames.state6_from_ned_frd if self.ned else marine_frames.state6_from_enu_flu
        if self.get_parameter("use_sensors").value:
            self.nav = sensor_estimation.DepthImu(
                depth_sensor_lever_arm_m=list(self.get_parameter("depth_sensor_m").value),
                water_density_kgpm3=self.get_parameter("water_density_kgpm3").value,
                gravity_mps2=self.get_parameter("gravity_mps2").value,
                atmospheric_pressure_pa=self.get_parameter("atmospheric_pressure_pa").value)
            self.gate = sensor_estimation.TickGate(self.get_parameter("sensor_latency_s").value)
            self._warned_late = False
            # Deeper than the default 10: a logger or plotter that falls behind loses none.
            self.estimate_pub = self.create_publisher(Odometry, "estimate", 100)
            # The sensors first: a tick waiting beside a sample is taken after it.
            self.create_subscription(Imu, "sensors/imu/imu", self._on_imu, 10)
            self.create_subscription(FluidPressure, "sensors/depth/pressure", self._on_pressure, 10)
            self.create_subscription(Clock, "/clock", self._on_clock, 10)
        else:
            self.create_subscription(Odometry, "odom", self._on_odom, 10)

    def _on_params(self, params):
        for p in params:
            if p.name == "depth_m":
                self.law.set_setpoint(p.value, self.law.psi_d_rad)
            elif p.name == "heading_deg":
                self.law.set_setpoint(self.law.z_d_m, math.radians(p.value))
        return SetParametersResult(successful=True)

    def _command(self, stamp, rudder_rad, stern_planes_rad):
        cmd = Float64MultiArray()
        cmd.layout.dim = [MultiArrayDimension(label=f"stamp={stamp.sec}.{stamp.nanosec:09d}", size=2, stride=2)]
        cmd.data = [float(rudder_rad), float(stern_planes_rad)]
        self.pub.publish(cmd)

    def _on_odom(self, msg):
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
        x = self.to_ned((p.x, p.y, p.z), (q.x, q.y, q.z, q.w), (lin.x, lin.y, lin.z), (ang.x, ang.y, ang.z))
        out = self.law.update(seconds(msg.header.stamp), x.down_m, x.theta_rad, x.q_radps,
                              x.horizontal.psi_rad, x.horizontal.r_radps)
        self._command(msg.header.stamp, out.rudder_rad, out.stern_planes_rad)

    # --- on the sensors -------------------------------------------------------------------
    def _on_imu(self, msg):
        if msg.orientation_covariance[0] < 0.0:  # REP 145: -1 when there is no orientation
            self.get_logger().error("sensors/imu/imu carries no orientation (no AHRS): the depth autopilot needs one",
                                    once=True)
            return
        q, w = msg.orientation, msg.angular_velocity
        a = self.to_ned((0.0, 0.0, 0.0), (q.x, q.y, q.z, q.w), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        omega = marine_frames.body_vector_frd((w.x, w.y, w.z), self.ned)
        self.gate.add(nanoseconds(msg.header.stamp), 0,
                      lambda: self.nav.imu(omega, a.phi_rad, a.theta_rad, a.horizontal.psi_rad))

    def _on_pressure(self, msg):
        p = msg.fluid_pressure
        self.gate.add(nanoseconds(msg.header.stamp), 1, lambda: self.nav.pressure(p))

    def _on_clock(self, msg):
        stamp = msg.clock
        self.gate.release(nanoseconds(stamp))
        if self.gate.late and not self._warned_late:
            self._warned_late = True
            self.get_logger().warn(
                f"a sensor sample came after the tick that was to use it ({self.gate.late} so far): "
                "the run depends on timing; set sensor_latency_s to the sensors' largest latency_s")
        est = self.nav.estimate()
        if est is None:
            self._command(stamp, 0.0, 0.0)
            return
        out = self.law.update(seconds(stamp), est.down_m, est.theta_rad, est.q_radps, est.psi_rad, est.r_radps)
        self._command(stamp, out.rudder_rad, out.stern_planes_rad)
        self._publish_estimate(stamp, est)

    def _publish_estimate(self, stamp, est):
        o = Odometry()
        o.header.stamp = stamp
        if self.ned:
            o.header.frame_id, o.child_frame_id = "world_ned", "base_link_frd"
            q = sensor_estimation.quaternion_ned_frd(est.phi_rad, est.theta_rad, est.psi_rad)
            o.pose.pose.position.z = est.down_m
            w = (est.p_radps, est.q_radps, est.r_radps)
        else:
            o.header.frame_id, o.child_frame_id = "world", "base_link"
            q = sensor_estimation.quaternion_enu_flu(est.phi_rad, est.theta_rad, est.psi_rad)
            o.pose.pose.position.z = -est.down_m
            w = (est.p_radps, -est.q_radps, -est.r_radps)
        o.pose.pose.orientation.x, o.pose.pose.orientation.y, o.pose.pose.orientation.z, o.pose.pose.orientation.w = q
        o.twist.twist.angular.x, o.twist.twist.angular.y, o.twist.twist.angular.z = w
        o.pose.covariance[0] = o.pose.covariance[7] = -1.0  # depth only: no north/east estimate
        self.estimate_pub.publish(o)


def main():
    spin_until_signal(RemusAutopilotNode)


if __name__ == "__main__":
    main()
