#!/usr/bin/env python3
"""Record live ROS 2 topics into a rosbag2 (MCAP or sqlite3), with no ROS 2 install.

    python3 tools/record.py run_bag -a --storage mcap --duration 30
    python3 tools/record.py run_bag /otter/odom /clock --storage sqlite3 --use-sim-time

Like `ros2 bag record`: it discovers publishers over DDS (the `cyclonedds` package), reads
each topic with the QoS its publisher offers (reliable or best effort, transient local for
latched topics such as /tf_static), and writes the CDR payloads unchanged with the `rosbags`
package. Message types come from the rosbags type store of the chosen distro (tools/dds_types.py),
so any standard ROS 2 message type records; topics of unknown types are skipped and listed.
Bag timestamps are the receive time: wall clock by default, the newest /clock with
--use-sim-time (as `ros2 bag record --use-sim-time`: 0 until the first /clock). ROS_DOMAIN_ID selects the domain.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication  # noqa: E402
from cyclonedds.core import Policy, Qos  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.util import duration  # noqa: E402
from rosbags import interfaces as bagqos  # noqa: E402
from rosbags.rosbag2 import StoragePlugin, Writer  # noqa: E402
from rosbags.typesys import Stores, get_typestore  # noqa: E402

from dds_types import IdlFactory, ros_topic_name, ros_type_name  # noqa: E402

STORES = {"jazzy": Stores.ROS2_JAZZY, "humble": Stores.ROS2_HUMBLE}
STORAGE = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}
_ZERO = bagqos.QosTime(0, 0)


@dataclass
class RecordedTopic:
    name: str
    ros_type: str
    reader: DataReader
    connection: object
    count: int = 0


@dataclass
class Recorder:
    """Discovers publishers and copies their samples into an open rosbags Writer."""

    dp: DomainParticipant
    writer: Writer
    distro: str = "jazzy"
    topics: list[str] | None = None  # None: all
    use_sim_time: bool = False
    depth: int = 1000
    recorded: dict[str, RecordedTopic] = field(default_factory=dict)
    skipped: dict[str, str] = field(default_factory=dict)

    def __post_init__(self):
        self.typestore = get_typestore(STORES[self.distro])
        self.idl = IdlFactory(self.typestore)
        self._pubs = BuiltinDataReader(self.dp, BuiltinTopicDcpsPublication)
        self._mine = self.dp.guid
        self._clock_ns: int | None = None

    def discover(self) -> None:
        for pub in self._pubs.take(N=1000):
            name = getattr(pub, "topic_name", None)
            if name is None or pub.participant_key == self._mine:
                continue
            topic = ros_topic_name(name)
            if topic is None or topic in self.recorded or (self.topics is not None and topic not in self.topics):
                continue
            ros_type = ros_type_name(pub.type_name)
            if ros_type is None or ros_type not in self.typestore.fielddefs:
                self.skipped[topic] = pub.type_name
                continue
            self._add(topic, ros_type, pub.qos)

    def _add(self, topic: str, ros_type: str, offered: Qos) -> None:
        reliable = isinstance(offered[Policy.Reliability], Policy.Reliability.Reliable)
        latched = offered[Policy.Durability] == Policy.Durability.TransientLocal
        qos = Qos(
            Policy.Reliability.Reliable(duration(milliseconds=100)) if reliable else Policy.Reliability.BestEffort,
            Policy.Durability.TransientLocal if latched else Policy.Durability.Volatile,
            Policy.History.KeepLast(self.depth),
        )
        reader = DataReader(self.dp, Topic(self.dp, "rt" + topic, self.idl(ros_type)), qos=qos)
        profile = bagqos.Qos(
            bagqos.QosHistory.KEEP_LAST,
            self.depth,
            bagqos.QosReliability.RELIABLE if reliable else bagqos.QosReliability.BEST_EFFORT,
            bagqos.QosDurability.TRANSIENT_LOCAL if latched else bagqos.QosDurability.VOLATILE,
            _ZERO,
            _ZERO,
            bagqos.QosLiveliness.AUTOMATIC,
            _ZERO,
            False,
        )
        conn = self.writer.add_connection(topic, ros_type, typestore=self.typestore, offered_qos_profiles=[profile])
        self.recorded[topic] = RecordedTopic(topic, ros_type, reader, conn)

    def poll(self) -> int:
        """Copy every waiting sample into the bag; returns how many."""
        n = 0
        clock = self.recorded.get("/clock")
        # /clock first, so that --use-sim-time stamps a tick's messages with that tick.
        order = ([clock] if clock else []) + [t for t in self.recorded.values() if t is not clock]
        for t in order:
            for sample in t.reader.take(N=1000):
                if type(sample).__name__ == "InvalidSample":
                    continue  # no data: a writer was disposed or went away
                if t is clock:
                    self._clock_ns = sample.clock.sec * 1_000_000_000 + sample.clock.nanosec
                if self.use_sim_time:
                    # As a ROS node with use_sim_time: time 0 until the first /clock.
                    stamp = self._clock_ns or 0
                else:
                    stamp = time.time_ns()
                self.writer.write(t.connection, stamp, sample.serialize())
                t.count += 1
                n += 1
        return n

    @property
    def sim_time_s(self) -> float | None:
        return None if self._clock_ns is None else self._clock_ns * 1e-9


def record(out: Path, storage: str = "mcap", distro: str = "jazzy", topics=None, duration_s=None,
           sim_duration_s=None, use_sim_time=False, domain=None, discovery_s=2.0, stop=None) -> Recorder:
    """Record until `duration_s` wall seconds, `sim_duration_s` of /clock, or `stop()` is true."""
    domain = int(os.environ.get("ROS_DOMAIN_ID", "0")) if domain is None else domain
    dp = DomainParticipant(domain)
    writer = Writer(out, version=9, storage_plugin=STORAGE[storage])
    writer.open()
    try:
        rec = Recorder(dp, writer, distro=distro, topics=topics, use_sim_time=use_sim_time)
        t0 = time.monotonic()
        sim0 = None
        while True:
            rec.discover()
            if rec.poll() == 0:
                time.sleep(0.001)
            if sim0 is None and rec.sim_time_s is not None:
                sim0 = rec.sim_time_s
            if stop is not None and stop():
                break
            if duration_s is not None and time.monotonic() - t0 >= duration_s:
                break
            if sim_duration_s is not None and sim0 is not None and rec.sim_time_s - sim0 >= sim_duration_s:
                break
        rec.poll()
    finally:
        writer.close()
    return rec


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path, help="bag directory to create")
    ap.add_argument("topics", nargs="*", help="topics to record (default with -a: all)")
    ap.add_argument("-a", "--all", action="store_true", help="record every topic")
    ap.add_argument("--storage", choices=sorted(STORAGE), default="mcap")
    ap.add_argument("--distro", choices=sorted(STORES), default="jazzy", help="type store for message definitions")
    ap.add_argument("--duration", type=float, help="stop after this many wall-clock seconds")
    ap.add_argument("--sim-duration", type=float, help="stop after this many seconds of /clock")
    ap.add_argument("--use-sim-time", action="store_true", help="stamp messages with /clock")
    args = ap.parse_args(argv)
    if not args.all and not args.topics:
        ap.error("give topics or -a")
    stopping = []
    signal.signal(signal.SIGINT, lambda *_: stopping.append(1))
    rec = record(args.out, args.storage, args.distro, None if args.all else args.topics, args.duration,
                 args.sim_duration, args.use_sim_time, stop=lambda: bool(stopping))
    for t in sorted(rec.recorded.values(), key=lambda t: t.name):
        print(f"{t.name:40s} {t.ros_type:40s} {t.count}")
    for name, typ in sorted(rec.skipped.items()):
        print(f"skipped {name} (type {typ} not in the {args.distro} type store)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
