"""The msg_examples/ payloads are valid messages of their ROS 2 types: every key is a field
of the type per rosbags' ROS 2 Jazzy definitions, and the values' kinds match."""

import pathlib

import pytest
from rosbags.typesys import Stores, get_typestore
from ruamel.yaml import YAML

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "msg_examples"
TYPES = {
    "cmd_wrench.yaml": "geometry_msgs/msg/Wrench",
    "cmd_wrench_stamped.yaml": "geometry_msgs/msg/WrenchStamped",
    "thrusters_cmd.yaml": "std_msgs/msg/Float64MultiArray",
    "thruster_cmd.yaml": "std_msgs/msg/Float64",
    "thruster_angle.yaml": "std_msgs/msg/Float64",
    "fins_cmd.yaml": "std_msgs/msg/Float64MultiArray",
    "fin_cmd.yaml": "std_msgs/msg/Float64",
}
TS = get_typestore(Stores.ROS2_JAZZY)


def check(value, msgtype, where):
    fields = dict(TS.fielddefs[msgtype][1])
    assert isinstance(value, dict), where
    for key, v in value.items():
        assert key in fields, f"{where}.{key} is not a field of {msgtype}"
        kind, detail = fields[key]
        if kind == 2:  # a message
            check(v, detail[0] if isinstance(detail, tuple) else detail, f"{where}.{key}")
        elif kind == 4:  # a sequence
            assert isinstance(v, list), f"{where}.{key}"
            inner_kind, inner = detail[0]
            for i, item in enumerate(v):
                if inner_kind == 2:
                    check(item, inner, f"{where}.{key}[{i}]")
                else:
                    assert isinstance(item, (int, float)), f"{where}.{key}[{i}]"
        elif kind == 1:  # a base type
            name = detail[0]
            if name.startswith("float"):
                assert isinstance(v, (int, float)) and not isinstance(v, bool), f"{where}.{key}"
            elif name == "string":
                assert isinstance(v, str), f"{where}.{key}"
            else:
                assert isinstance(v, int), f"{where}.{key}"


@pytest.mark.parametrize("name", sorted(TYPES))
def test_example_is_a_valid_message(name):
    value = YAML(typ="safe").load((EXAMPLES / name).read_text())
    check(value, TYPES[name], name)


def test_every_subscribed_type_has_an_example():
    assert sorted(p.name for p in EXAMPLES.glob("*.yaml")) == sorted(TYPES)
