"""cyclonedds IDL classes for any ROS 2 message type, built from a rosbags type store.

The recorder needs a Python type per topic to read it with cyclonedds; rosbags already knows
every standard message definition (Humble, Jazzy, ...), so the classes are generated from
its field definitions instead of being written by hand. DDS names follow rmw's mapping:
ROS type `pkg/msg/Name` is DDS type `pkg::msg::dds_::Name_`, ROS topic `/a/b` is `rt/a/b`.
Plain structs only (final extensibility, XCDR1), as rmw_cyclonedds and RustDDS use.
"""

from __future__ import annotations

from cyclonedds.idl import make_idl_struct
import cyclonedds.idl.types as T
from rosbags.typesys.store import Nodetype

_BASE = {
    "bool": bool,
    "byte": T.uint8,
    "char": T.uint8,
    "int8": T.int8,
    "uint8": T.uint8,
    "int16": T.int16,
    "uint16": T.uint16,
    "int32": T.int32,
    "uint32": T.uint32,
    "int64": T.int64,
    "uint64": T.uint64,
    "float32": T.float32,
    "float64": T.float64,
}


def dds_type_name(ros_type: str) -> str:
    """`nav_msgs/msg/Odometry` -> `nav_msgs::msg::dds_::Odometry_`."""
    pkg, kind, name = ros_type.split("/")
    return f"{pkg}::{kind}::dds_::{name}_"


def ros_type_name(dds_type: str) -> str | None:
    """`nav_msgs::msg::dds_::Odometry_` -> `nav_msgs/msg/Odometry`; None if not a ROS type."""
    parts = dds_type.split("::")
    if len(parts) != 4 or parts[2] != "dds_" or not parts[3].endswith("_"):
        return None
    return f"{parts[0]}/{parts[1]}/{parts[3][:-1]}"


def ros_topic_name(dds_topic: str) -> str | None:
    """`rt/otter/odom` -> `/otter/odom`; None for services and DDS-internal topics."""
    return dds_topic[2:] if dds_topic.startswith("rt/") else None


class IdlFactory:
    """Builds (and caches) one IDL class per ROS message type of a rosbags type store."""

    def __init__(self, typestore):
        self.typestore = typestore
        self._cache: dict[str, type] = {}

    def __call__(self, ros_type: str) -> type:
        cls = self._cache.get(ros_type)
        if cls is None:
            if ros_type not in self.typestore.fielddefs:
                raise KeyError(f"message type {ros_type} is not in the type store")
            _, fields = self.typestore.fielddefs[ros_type]
            annotations = {name: self._field(desc) for name, desc in fields}
            class_name = ros_type.replace("/", "_")
            cls = make_idl_struct(class_name, dds_type_name(ros_type), annotations)
            self._cache[ros_type] = cls
        return cls

    def _field(self, desc):
        kind, arg = desc
        if kind == Nodetype.BASE:
            name, bound = arg
            if name == "string":
                return T.bounded_str[bound] if bound else str
            if name == "wstring":
                raise TypeError("wstring fields are not supported")
            return _BASE[name]
        if kind == Nodetype.NAME:
            return self(arg)
        if kind == Nodetype.ARRAY:
            inner, n = arg
            return T.array[self._field(inner), n]
        if kind == Nodetype.SEQUENCE:
            inner, bound = arg
            return T.sequence[self._field(inner), bound] if bound else T.sequence[self._field(inner)]
        raise TypeError(f"unsupported field kind {kind}")
