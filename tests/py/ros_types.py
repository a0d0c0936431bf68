"""ROS 2 message types as cyclonedds IDL structs: the independent peer's view of the wire.

Written from the ROS 2 .msg/.srv definitions (Jazzy), field for field in declaration
order (CDR is positional). Plain final structs only: keys, @appendable or @optional would
switch Cyclone to XCDR2, which ROS 2 does not speak. DDS names follow the ROS 2 mapping:
topic `rt/<name>`, type `<pkg>::msg::dds_::<Type>_`; services `rq/<name>Request` and
`rr/<name>Reply` with `<pkg>::srv::dds_::<Type>_Request_` / `_Response_`.

Shared by the node tests (tests/py/test_node_*.py) and the controller tests.
"""

from dataclasses import dataclass, field

from cyclonedds.idl import IdlStruct
import cyclonedds.idl.types as t


def _msg(pkg, name):
    return f"{pkg}::msg::dds_::{name}_"


# --- builtin_interfaces ---------------------------------------------------------------
@dataclass
class Time(IdlStruct, typename=_msg("builtin_interfaces", "Time")):
    sec: t.int32 = 0
    nanosec: t.uint32 = 0

    def to_sec(self):
        return self.sec + self.nanosec * 1e-9


@dataclass
class Duration(IdlStruct, typename=_msg("builtin_interfaces", "Duration")):
    sec: t.int32 = 0
    nanosec: t.uint32 = 0


def time_from_sec(s):
    sec = int(s // 1)
    return Time(sec=sec, nanosec=int(round((s - sec) * 1e9)) % 1_000_000_000)


# --- std_msgs -------------------------------------------------------------------------
@dataclass
class Header(IdlStruct, typename=_msg("std_msgs", "Header")):
    stamp: Time = field(default_factory=Time)
    frame_id: str = ""


@dataclass
class Float64(IdlStruct, typename=_msg("std_msgs", "Float64")):
    data: t.float64 = 0.0


@dataclass
class MultiArrayDimension(IdlStruct, typename=_msg("std_msgs", "MultiArrayDimension")):
    label: str = ""
    size: t.uint32 = 0
    stride: t.uint32 = 0


@dataclass
class MultiArrayLayout(IdlStruct, typename=_msg("std_msgs", "MultiArrayLayout")):
    dim: t.sequence[MultiArrayDimension] = field(default_factory=list)
    data_offset: t.uint32 = 0


@dataclass
class Float64MultiArray(IdlStruct, typename=_msg("std_msgs", "Float64MultiArray")):
    layout: MultiArrayLayout = field(default_factory=MultiArrayLayout)
    data: t.sequence[t.float64] = field(default_factory=list)


# --- geometry_msgs --------------------------------------------------------------------
@dataclass
class Vector3(IdlStruct, typename=_msg("geometry_msgs", "Vector3")):
    x: t.float64 = 0.0
    y: t.float64 = 0.0
    z: t.float64 = 0.0


@dataclass
class Point(IdlStruct, typename=_msg("geometry_msgs", "Point")):
    x: t.float64 = 0.0
    y: t.float64 = 0.0
    z: t.float64 = 0.0


@dataclass
class Quaternion(IdlStruct, typename=_msg("geometry_msgs", "Quaternion")):
    x: t.float64 = 0.0
    y: t.float64 = 0.0
    z: t.float64 = 0.0
    w: t.float64 = 1.0


@dataclass
class Pose(IdlStruct, typename=_msg("geometry_msgs", "Pose")):
    position: Point = field(default_factory=Point)
    orientation: Quaternion = field(default_factory=Quaternion)


@dataclass
class PoseWithCovariance(IdlStruct, typename=_msg("geometry_msgs", "PoseWithCovariance")):
    pose: Pose = field(default_factory=Pose)
    covariance: t.array[t.float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class Twist(IdlStruct, typename=_msg("geometry_msgs", "Twist")):
    linear: Vector3 = field(default_factory=Vector3)
    angular: Vector3 = field(default_factory=Vector3)


@dataclass
class TwistWithCovariance(IdlStruct, typename=_msg("geometry_msgs", "TwistWithCovariance")):
    twist: Twist = field(default_factory=Twist)
    covariance: t.array[t.float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class Accel(IdlStruct, typename=_msg("geometry_msgs", "Accel")):
    linear: Vector3 = field(default_factory=Vector3)
    angular: Vector3 = field(default_factory=Vector3)


@dataclass
class Wrench(IdlStruct, typename=_msg("geometry_msgs", "Wrench")):
    force: Vector3 = field(default_factory=Vector3)
    torque: Vector3 = field(default_factory=Vector3)


@dataclass
class PoseStamped(IdlStruct, typename=_msg("geometry_msgs", "PoseStamped")):
    header: Header = field(default_factory=Header)
    pose: Pose = field(default_factory=Pose)


@dataclass
class PointStamped(IdlStruct, typename=_msg("geometry_msgs", "PointStamped")):
    header: Header = field(default_factory=Header)
    point: Point = field(default_factory=Point)


@dataclass
class TwistStamped(IdlStruct, typename=_msg("geometry_msgs", "TwistStamped")):
    header: Header = field(default_factory=Header)
    twist: Twist = field(default_factory=Twist)


@dataclass
class AccelStamped(IdlStruct, typename=_msg("geometry_msgs", "AccelStamped")):
    header: Header = field(default_factory=Header)
    accel: Accel = field(default_factory=Accel)


@dataclass
class WrenchStamped(IdlStruct, typename=_msg("geometry_msgs", "WrenchStamped")):
    header: Header = field(default_factory=Header)
    wrench: Wrench = field(default_factory=Wrench)


@dataclass
class Vector3Stamped(IdlStruct, typename=_msg("geometry_msgs", "Vector3Stamped")):
    header: Header = field(default_factory=Header)
    vector: Vector3 = field(default_factory=Vector3)


@dataclass
class Transform(IdlStruct, typename=_msg("geometry_msgs", "Transform")):
    translation: Vector3 = field(default_factory=Vector3)
    rotation: Quaternion = field(default_factory=Quaternion)


@dataclass
class TransformStamped(IdlStruct, typename=_msg("geometry_msgs", "TransformStamped")):
    header: Header = field(default_factory=Header)
    child_frame_id: str = ""
    transform: Transform = field(default_factory=Transform)


# --- nav_msgs, tf2_msgs, rosgraph_msgs --------------------------------------------------
@dataclass
class Odometry(IdlStruct, typename=_msg("nav_msgs", "Odometry")):
    header: Header = field(default_factory=Header)
    child_frame_id: str = ""
    pose: PoseWithCovariance = field(default_factory=PoseWithCovariance)
    twist: TwistWithCovariance = field(default_factory=TwistWithCovariance)


@dataclass
class TFMessage(IdlStruct, typename=_msg("tf2_msgs", "TFMessage")):
    transforms: t.sequence[TransformStamped] = field(default_factory=list)


@dataclass
class Clock(IdlStruct, typename=_msg("rosgraph_msgs", "Clock")):
    clock: Time = field(default_factory=Time)


# --- diagnostic_msgs --------------------------------------------------------------------
@dataclass
class KeyValue(IdlStruct, typename=_msg("diagnostic_msgs", "KeyValue")):
    key: str = ""
    value: str = ""


@dataclass
class DiagnosticStatus(IdlStruct, typename=_msg("diagnostic_msgs", "DiagnosticStatus")):
    level: t.uint8 = 0  # byte in .msg: OK=0 WARN=1 ERROR=2 STALE=3
    name: str = ""
    message: str = ""
    hardware_id: str = ""
    values: t.sequence[KeyValue] = field(default_factory=list)


@dataclass
class DiagnosticArray(IdlStruct, typename=_msg("diagnostic_msgs", "DiagnosticArray")):
    header: Header = field(default_factory=Header)
    status: t.sequence[DiagnosticStatus] = field(default_factory=list)


# --- services ---------------------------------------------------------------------------
# The rmw_cyclonedds_cpp service mapping ("Cyclone" in ros2-client) puts a 16-byte header
# in front of every request and reply: the low 8 bytes of the client's GUID and a 64-bit
# sequence number (high i32, low u32). The structs below inline that header; the Fast DDS
# ("Enhanced") mapping carries the request id in inline QoS instead, so its payloads are
# the bare request, as in the *_Plain structs.
def _srv(pkg, name, part):
    return f"{pkg}::srv::dds_::{name}_{part}_"


@dataclass
class TriggerRequest(IdlStruct, typename=_srv("std_srvs", "Trigger", "Request")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    structure_needs_at_least_one_field: t.uint8 = 0


@dataclass
class TriggerResponse(IdlStruct, typename=_srv("std_srvs", "Trigger", "Response")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    success: bool = False
    message: str = ""


@dataclass
class SetBoolRequest(IdlStruct, typename=_srv("std_srvs", "SetBool", "Request")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    data: bool = False


@dataclass
class SetBoolResponse(IdlStruct, typename=_srv("std_srvs", "SetBool", "Response")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    success: bool = False
    message: str = ""


# --- rcl_interfaces (parameters) --------------------------------------------------------
# ParameterType constants.
PARAMETER_NOT_SET, PARAMETER_BOOL, PARAMETER_INTEGER, PARAMETER_DOUBLE, PARAMETER_STRING = 0, 1, 2, 3, 4


@dataclass
class ParameterValue(IdlStruct, typename=_msg("rcl_interfaces", "ParameterValue")):
    type: t.uint8 = 0
    bool_value: bool = False
    integer_value: t.int64 = 0
    double_value: t.float64 = 0.0
    string_value: str = ""
    byte_array_value: t.sequence[t.uint8] = field(default_factory=list)
    bool_array_value: t.sequence[bool] = field(default_factory=list)
    integer_array_value: t.sequence[t.int64] = field(default_factory=list)
    double_array_value: t.sequence[t.float64] = field(default_factory=list)
    string_array_value: t.sequence[str] = field(default_factory=list)


@dataclass
class Parameter(IdlStruct, typename=_msg("rcl_interfaces", "Parameter")):
    name: str = ""
    value: ParameterValue = field(default_factory=ParameterValue)


@dataclass
class SetParametersResult(IdlStruct, typename=_msg("rcl_interfaces", "SetParametersResult")):
    successful: bool = False
    reason: str = ""


@dataclass
class ParameterEvent(IdlStruct, typename=_msg("rcl_interfaces", "ParameterEvent")):
    stamp: Time = field(default_factory=Time)
    node: str = ""
    new_parameters: t.sequence[Parameter] = field(default_factory=list)
    changed_parameters: t.sequence[Parameter] = field(default_factory=list)
    deleted_parameters: t.sequence[Parameter] = field(default_factory=list)


@dataclass
class SetParametersRequest(IdlStruct, typename=_srv("rcl_interfaces", "SetParameters", "Request")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    parameters: t.sequence[Parameter] = field(default_factory=list)


@dataclass
class SetParametersResponse(IdlStruct, typename=_srv("rcl_interfaces", "SetParameters", "Response")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    results: t.sequence[SetParametersResult] = field(default_factory=list)


@dataclass
class SetParametersAtomicallyRequest(IdlStruct, typename=_srv("rcl_interfaces", "SetParametersAtomically", "Request")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    parameters: t.sequence[Parameter] = field(default_factory=list)


@dataclass
class SetParametersAtomicallyResponse(IdlStruct, typename=_srv("rcl_interfaces", "SetParametersAtomically", "Response")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    result: SetParametersResult = field(default_factory=SetParametersResult)


@dataclass
class GetParametersRequest(IdlStruct, typename=_srv("rcl_interfaces", "GetParameters", "Request")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    names: t.sequence[str] = field(default_factory=list)


@dataclass
class GetParametersResponse(IdlStruct, typename=_srv("rcl_interfaces", "GetParameters", "Response")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    values: t.sequence[ParameterValue] = field(default_factory=list)


@dataclass
class ListParametersRequest(IdlStruct, typename=_srv("rcl_interfaces", "ListParameters", "Request")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    prefixes: t.sequence[str] = field(default_factory=list)
    depth: t.uint64 = 0


@dataclass
class ListParametersResult(IdlStruct, typename=_msg("rcl_interfaces", "ListParametersResult")):
    names: t.sequence[str] = field(default_factory=list)
    prefixes: t.sequence[str] = field(default_factory=list)


@dataclass
class ListParametersResponse(IdlStruct, typename=_srv("rcl_interfaces", "ListParameters", "Response")):
    client_guid_low: t.array[t.uint8, 8] = field(default_factory=lambda: [0] * 8)
    seq_high: t.int32 = 0
    seq_low: t.uint32 = 0
    result: ListParametersResult = field(default_factory=ListParametersResult)


def dds_type_name(cls):
    """The DDS type name a class announces (what discovery must show)."""
    return cls.__idl_typename__
