"""The ROS 2 distribution the node was built for, seen on the wire: its `ros_discovery_info`
(rmw_dds_common/msg/ParticipantEntitiesInfo) carries 16-byte GIDs for Jazzy (the default
build) and 24-byte GIDs for Humble (`--no-default-features --features ros,humble`). The raw
CDR is decoded by rosbags with that distribution's message definitions, and must not decode
consistently with the other's.

The binary under test is $VESSEL_SIM_BIN (conftest) and the distribution it was built for
$VESSEL_SIM_DISTRO (jazzy unless set; tests/run_all.sh runs this file against the Humble
build too)."""

import os
import time
from dataclasses import dataclass, field

import cyclonedds.idl.types as t
from cyclonedds._clayer import ddspy_take
from cyclonedds.core import InstanceState, Policy, Qos, SampleState, ViewState
from cyclonedds.idl import IdlStruct
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from rosbags.typesys import Stores, get_typestore

from conftest import scenario_yaml

DISTRO = os.environ.get("VESSEL_SIM_DISTRO", "jazzy")
STORES = {"jazzy": Stores.ROS2_JAZZY, "humble": Stores.ROS2_HUMBLE}
GID_BYTES = {"jazzy": 16, "humble": 24}
TYPE = "rmw_dds_common/msg/ParticipantEntitiesInfo"
# As rmw publishes it: reliable, transient local, keep-last 1.
DISCOVERY_QOS = Qos(
    Policy.Reliability.Reliable(duration(milliseconds=100)),
    Policy.Durability.TransientLocal,
    Policy.History.KeepLast(1),
)


# A stand-in type to subscribe with (matched by name); the payload is taken raw, undecoded.
@dataclass
class _Gid(IdlStruct, typename="rmw_dds_common::msg::dds_::Gid_"):
    data: t.array[t.uint8, 16] = field(default_factory=lambda: [0] * 16)


@dataclass
class _ParticipantEntitiesInfo(IdlStruct, typename="rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_"):
    gid: _Gid = field(default_factory=_Gid)


def _discovery_reader(peer):
    return DataReader(peer.dp, Topic(peer.dp, "ros_discovery_info", _ParticipantEntitiesInfo), qos=DISCOVERY_QOS)


def _discovery_info(reader, timeout=10.0):
    """The raw samples taken from `reader` since the last call, in the order the writer sent
    them (one reader throughout: a new transient-local reader may be handed the writer's
    older samples first, and a poll that returned then would see a stale entity list)."""
    mask = SampleState.Any | ViewState.Any | InstanceState.Any
    deadline = time.monotonic() + timeout
    while True:
        got = [bytes(d) for d, info in ddspy_take(reader._ref, mask, 100) if info.valid_data]
        if got:
            return got
        assert time.monotonic() < deadline, "no ros_discovery_info from the node"
        time.sleep(0.02)


def _decodes_consistently(store, raw):
    try:
        msg = store.deserialize_cdr(raw, TYPE)
        again = bytes(store.serialize_cdr(msg, TYPE))
    except Exception:
        return None
    return msg if raw[:len(again)] == again and len(raw) - len(again) < 4 else None


def test_discovery_info_has_the_gids_of_the_distribution_built_for(sim):
    node = sim(scenario_yaml(mode="realtime", rate_hz=50))
    p = node.peer
    # The node announces its entities as it creates them: wait for the full set (the 20
    # writers and 8 readers of the Otter's topics and services, and more).
    raws = []
    reader = _discovery_reader(p)
    deadline = time.monotonic() + 15
    while True:
        raws += _discovery_info(reader)
        last = _decodes_consistently(get_typestore(STORES[DISTRO]), raws[-1])
        info = last and {(x.node_namespace, x.node_name): x for x in last.node_entities_info_seq}.get(("/otter", "vessel_sim"))
        if info and len(info.writer_gid_seq) >= 20 and len(info.reader_gid_seq) >= 8:
            break
        assert time.monotonic() < deadline, f"ros_discovery_info incomplete or not {DISTRO}: {last}"
        time.sleep(0.2)
    # The node's participant GUID, from DDS discovery (independent of ros_discovery_info).
    node_guids = {s.participant_key.bytes for s in p.remote("pub", "rt/clock")}
    assert len(node_guids) == 1
    guid = node_guids.pop()
    store = get_typestore(STORES[DISTRO])
    other = [d for d in STORES if d != DISTRO][0]
    n = GID_BYTES[DISTRO]
    for raw in raws:
        msg = _decodes_consistently(store, raw)
        assert msg is not None, f"ros_discovery_info does not decode with the {DISTRO} definitions"
        assert _decodes_consistently(get_typestore(STORES[other]), raw) is None, f"it also decodes as {other}"
        gid = bytes(msg.gid.data)
        assert len(gid) == n and gid[:16] == guid and gid[16:] == bytes(n - 16), gid.hex()
        nodes = {(x.node_namespace, x.node_name): x for x in msg.node_entities_info_seq}
        info = nodes.get(("/otter", "vessel_sim"))
        if info is None:
            continue
        # Its readers and writers are this participant's entities, each a GID of n bytes.
        for g in list(info.writer_gid_seq) + list(info.reader_gid_seq):
            b = bytes(g.data)
            assert len(b) == n and b[:12] == guid[:12] and b[16:] == bytes(n - 16)
    print(f"{DISTRO}: ros_discovery_info {len(raws[-1])} bytes, {n}-byte GIDs, "
          f"{len(info.writer_gid_seq)} writers, {len(info.reader_gid_seq)} readers")
