"""rclpy wrapper of the Otter heading-and-speed autopilot (control law in control_law.py).

    python3 examples/otter_autopilot/node.py --ros-args -p heading_deg:=45.0 -p speed_mps:=1.5 \
        -p use_sim_time:=true [-p use_sensors:=true -p declination_deg:=3.9]

Answers each tick with one std_msgs/Float64MultiArray on `thrusters/cmd`: the shaft speeds
(rad/s) of both propellers in the vessel file's order (port, starboard), with the tick's stamp
in `layout.dim[0].label` as `stamp=<sec>.<nanosec>`. One message sets both propellers at once
(two Float64 topics could straddle a tick), and the stamp lets the simulator's lockstep mode
know tick k is answered.

State, by `use_sensors`:
- false (default): the ground truth, `odom` (nav_msgs/Odometry); each sample is a tick.
- true: what the craft's own sensors give (sensor_estimation.CompassGyroGnss): heading from
  `sensors/compass/magnetic_field` and the gyro of `sensors/imu/imu` (roll and pitch from its
  AHRS output) through a complementary filter, surge speed from `sensors/gnss/vel`, position
  from `sensors/gnss/fix`. Each `/clock` message is a tick: the command uses
  the samples stamped before the previous tick less sensor_latency_s (sensor_estimation.TickGate:
  a tick's own samples come after its /clock, some even after the next one), so a lockstep
  run is deterministic; the estimate is
  published on `estimate` (nav_msgs/Odometry: north and east of CO from the fix, less the
  antenna's lever arm, moved on with the GNSS velocity; orientation; surge speed and yaw rate).
  Until the first compass and GNSS velocity samples the propellers stop; while the GNSS
  velocity is more than 1 s old (an outage) the speed loop holds its thrust.
Parameters: heading_deg (NED, clockwise from North), speed_mps, frames (`enu` or `ned`, as
the simulator publishes), use_sensors, declination_deg (local magnetic declination, East
positive), heading_time_constant_s (compass weight of the filter), gnss_antenna_m (antenna
lever arm from CO, FRD, m: the Otter's mast), sensor_latency_s (the largest `latency_s` of
those sensors in the scenario; the catalogue's: 0), origin_lat_deg and origin_lon_deg (the
WGS-84 point of the estimate's north = east = 0, the scenario's `origin`; default: the first
fix).
"""

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from geometry_msgs.msg import TwistWithCovarianceStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rcl_interfaces.msg import SetParametersResult  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import Imu, MagneticField, NavSatFix, NavSatStatus  # noqa: E402
from std_msgs.msg import Float64MultiArray, MultiArrayDimension  # noqa: E402

import marine_frames  # noqa: E402
import sensor_estimation  # noqa: E402
from ros_main import spin_until_signal  # noqa: E402
from otter_autopilot.control_law import HeadingSpeedAutopilot  # noqa: E402


def seconds(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


def nanoseconds(stamp):
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class OtterAutopilotNode(Node):
    def __init__(self):
        super().__init__("otter_autopilot")
        self.declare_parameter("heading_deg", 0.0)
        self.declare_parameter("speed_mps", 1.0)
        self.declare_parameter("frames", "enu")
        self.declare_parameter("use_sensors", False)
        self.declare_parameter("declination_deg", 0.0)
        self.declare_parameter("heading_time_constant_s", 2.0)
        self.declare_parameter("gnss_antenna_m", [-0.3, 0.0, -0.8])
        self.declare_parameter("sensor_latency_s", 0.0)
        self.declare_parameter("origin_lat_deg", math.nan)
        self.declare_parameter("origin_lon_deg", math.nan)
        self.law = HeadingSpeedAutopilot()
        self._apply_setpoint()
        self.add_on_set_parameters_callback(self._on_params)
        self.pub = self.create_publisher(Float64MultiArray, "thrusters/cmd", 10)
        self.ned = self.get_parameter("frames").value == "ned"
        self.to_ned = marine_frames.state_from_ned_frd if self.ned else marine_frames.state_from_enu_flu
        if self.get_parameter("use_sensors").value:
            lat0, lon0 = self.get_parameter("origin_lat_deg").value, self.get_parameter("origin_lon_deg").value
            self.nav = sensor_estimation.CompassGyroGnss(
                declination_rad=math.radians(self.get_parameter("declination_deg").value),
                time_constant_s=self.get_parameter("heading_time_constant_s").value,
                gnss_lever_arm_m=list(self.get_parameter("gnss_antenna_m").value),
                origin=None if math.isnan(lat0) or math.isnan(lon0) else sensor_estimation.SmallDistanceMap(lat0, lon0))
            self.gate = sensor_estimation.TickGate(self.get_parameter("sensor_latency_s").value)
            self._warned_late = False
            # Deeper than the default 10: a logger or plotter that falls behind loses none.
            self.estimate_pub = self.create_publisher(Odometry, "estimate", 100)
            self.world_frame = ""
            # The sensors first: a tick waiting beside a sample is taken after it.
            self.create_subscription(Imu, "sensors/imu/imu", self._on_imu, 10)
            self.create_subscription(MagneticField, "sensors/compass/magnetic_field", self._on_magnetic_field, 10)
            self.create_subscription(NavSatFix, "sensors/gnss/fix", self._on_fix, 10)
            self.create_subscription(TwistWithCovarianceStamped, "sensors/gnss/vel", self._on_gnss_vel, 10)
            self.create_subscription(Clock, "/clock", self._on_clock, 10)
        else:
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

    def _command(self, stamp, shaft_speeds_radps):
        cmd = Float64MultiArray()
        cmd.layout.dim = [MultiArrayDimension(label=f"stamp={stamp.sec}.{stamp.nanosec:09d}", size=2, stride=2)]
        cmd.data = [float(n) for n in shaft_speeds_radps]
        self.pub.publish(cmd)

    def _on_odom(self, msg):
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
        x = self.to_ned((p.x, p.y, p.z), (q.x, q.y, q.z, q.w), (lin.x, lin.y, lin.z), (ang.x, ang.y, ang.z))
        out = self.law.update(seconds(msg.header.stamp), x.psi_rad, x.r_radps, x.u_mps)
        self._command(msg.header.stamp, out.shaft_speed_radps)

    # --- on the sensors -------------------------------------------------------------------
    def _on_imu(self, msg):
        w = msg.angular_velocity
        omega = marine_frames.body_vector_frd((w.x, w.y, w.z), self.ned)
        phi = theta = None
        if msg.orientation_covariance[0] >= 0.0:  # REP 145: -1 when there is no orientation
            q = msg.orientation
            to6 = marine_frames.state6_from_ned_frd if self.ned else marine_frames.state6_from_enu_flu
            a = to6((0.0, 0.0, 0.0), (q.x, q.y, q.z, q.w), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
            phi, theta = a.phi_rad, a.theta_rad
        t = msg.header.stamp
        self.gate.add(nanoseconds(t), 0, lambda: self.nav.imu(seconds(t), omega, phi, theta))

    def _on_magnetic_field(self, msg):
        m, t = msg.magnetic_field, msg.header.stamp
        m_frd = marine_frames.body_vector_frd((m.x, m.y, m.z), self.ned)
        self.gate.add(nanoseconds(t), 1, lambda: self.nav.magnetometer(seconds(t), m_frd))

    def _on_fix(self, msg):
        t, has_fix, lat, lon = msg.header.stamp, msg.status.status >= NavSatStatus.STATUS_FIX, msg.latitude, msg.longitude
        self.gate.add(nanoseconds(t), 2, lambda: self.nav.gnss_fix(seconds(t), has_fix, lat, lon))

    def _on_gnss_vel(self, msg):
        v = msg.twist.twist.linear
        n, e, _ = marine_frames.world_vector_ned((v.x, v.y, v.z), self.ned)
        t = msg.header.stamp
        self.gate.add(nanoseconds(t), 3, lambda: self.nav.gnss_velocity(seconds(t), n, e))
        self.world_frame = msg.header.frame_id

    def _on_clock(self, msg):
        stamp = msg.clock
        t_s = seconds(stamp)
        self.gate.release(nanoseconds(stamp))
        if self.gate.late and not self._warned_late:
            self._warned_late = True
            self.get_logger().warn(
                f"a sensor sample came after the tick that was to use it ({self.gate.late} so far): "
                "the run depends on timing; set sensor_latency_s to the sensors' largest latency_s")
        est = self.nav.estimate(t_s)
        if est is None:
            self._command(stamp, (0.0, 0.0))
            return
        # A stale speed (a GNSS outage) is no measurement: the speed loop holds.
        out = self.law.update(t_s, est.psi_rad, est.r_radps, est.u_mps if est.speed_fresh else None)
        self._command(stamp, out.shaft_speed_radps)
        self._publish_estimate(stamp, est)

    def _publish_estimate(self, stamp, est):
        o = Odometry()
        o.header.stamp = stamp
        o.header.frame_id = self.world_frame
        if self.ned:
            o.child_frame_id = "base_link_frd"
            q = sensor_estimation.quaternion_ned_frd(est.phi_rad, est.theta_rad, est.psi_rad)
            o.twist.twist.linear.x, o.twist.twist.angular.z = est.u_mps, est.r_radps
        else:
            o.child_frame_id = "base_link"
            q = sensor_estimation.quaternion_enu_flu(est.phi_rad, est.theta_rad, est.psi_rad)
            o.twist.twist.linear.x, o.twist.twist.angular.z = est.u_mps, -est.r_radps
        o.pose.pose.orientation.x, o.pose.pose.orientation.y, o.pose.pose.orientation.z, o.pose.pose.orientation.w = q
        if est.north_m is None:
            o.pose.covariance[0] = o.pose.covariance[7] = -1.0  # no fix yet
        elif self.ned:
            o.pose.pose.position.x, o.pose.pose.position.y = est.north_m, est.east_m
        else:
            o.pose.pose.position.x, o.pose.pose.position.y = est.east_m, est.north_m
        o.pose.covariance[14] = -1.0  # no height estimate
        if not est.speed_fresh:
            o.twist.covariance[0] = -1.0  # the surge speed shown is the last one, stale
        self.estimate_pub.publish(o)


def main():
    spin_until_signal(OtterAutopilotNode)


if __name__ == "__main__":
    main()
