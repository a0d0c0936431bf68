"""Start the simulator with a scenario and, optionally, one of the example controllers.

    ros2 launch vessel-sim vessel_sim.launch.py                                 # the embedded default scenario
    ros2 launch vessel-sim vessel_sim.launch.py scenario:=/path/to/scenario.yaml namespace:=/boat
    ros2 launch vessel-sim vessel_sim.launch.py controller:=otter_autopilot controller_params:="heading_deg:=60.0 speed_mps:=1.5"
    ros2 launch launch/vessel_sim.launch.py binary:=target/release/vessel-sim controller:=supply_dp   # from the repository

Arguments:
  scenario           a scenario file; empty: the controller's example scenario
                     (examples/scenarios/<controller>.yaml), or the embedded default without one
  namespace          the simulator's namespace (`-r __ns:=`); empty: the scenario's
  controller         none | otter_autopilot | supply_dp | remus_autopilot (examples/<name>/node.py,
                     run in the scenario's namespace with use_sim_time, as docs/controllers.md runs it)
  controller_params  "name:=value ..." for the controller (`-p` each)
  binary             run this vessel-sim binary instead of the installed package's executable

The files are found beside this launch file: in the repository (launch/ beside examples/ and
config/) and in a colcon install (share/vessel-sim/{launch,examples,config}, installed by
cargo-ament-build from [package.metadata.ros] in Cargo.toml).
"""

import shlex
import sys
from pathlib import Path

PACKAGE = "vessel-sim"
EXECUTABLE = "vessel-sim"
ROOT = Path(__file__).resolve().parent.parent
# Each example controller, the namespace its scenario and node use.
CONTROLLERS = {"otter_autopilot": "/otter", "supply_dp": "/supply", "remus_autopilot": "/remus"}
ARGUMENTS = {
    "scenario": ("", "scenario file ('' = the controller's example scenario, or the embedded default)"),
    "namespace": ("", "simulator namespace ('' = the scenario's)"),
    "controller": ("none", "none | " + " | ".join(CONTROLLERS)),
    "controller_params": ("", "controller parameters, 'name:=value ...'"),
    "binary": ("", "a vessel-sim binary to run instead of the installed executable"),
}


def processes(scenario="", namespace="", controller="none", controller_params="", binary=""):
    """What the launch starts, as (name, argv) with argv[0] the program; the simulator first.
    `None` as argv[0] stands for the installed package's executable."""
    if controller != "none" and controller not in CONTROLLERS:
        raise ValueError(f"controller:={controller}: expected none or one of {', '.join(CONTROLLERS)}")
    if not scenario and controller != "none":
        scenario = str(ROOT / "examples" / "scenarios" / f"{controller}.yaml")
    sim = [binary or None, "run"] + ([scenario] if scenario else [])
    if namespace:
        sim += ["--ros-args", "-r", f"__ns:={namespace}"]
    out = [("vessel_sim", sim)]
    if controller != "none":
        ns = namespace or CONTROLLERS[controller]
        argv = [sys.executable, str(ROOT / "examples" / controller / "node.py"), "--ros-args", "-r", f"__ns:={ns}",
                "-p", "use_sim_time:=true"]
        for p in shlex.split(controller_params):
            argv += ["-p", p]
        out.append((controller, argv))
    return out


def generate_launch_description():
    from launch import LaunchDescription
    from launch.actions import DeclareLaunchArgument, ExecuteProcess, OpaqueFunction
    from launch.substitutions import LaunchConfiguration
    from launch_ros.actions import Node

    def actions(context):
        values = {k: LaunchConfiguration(k).perform(context) for k in ARGUMENTS}
        out = []
        for name, argv in processes(**values):
            if argv[0] is None:
                # No name or namespace of launch_ros own: the ROS arguments are in argv already.
                out.append(Node(package=PACKAGE, executable=EXECUTABLE, arguments=argv[1:], output="screen"))
            else:
                out.append(ExecuteProcess(cmd=argv, name=name, output="screen"))
        return out

    return LaunchDescription(
        [DeclareLaunchArgument(k, default_value=d, description=doc) for k, (d, doc) in ARGUMENTS.items()]
        + [OpaqueFunction(function=actions)]
    )
