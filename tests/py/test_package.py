"""The ROS 2 package files, parsed as colcon and ros2 launch read them: package.xml by catkin_pkg
(the parser colcon-ros uses), Cargo.toml by tomllib, the launch file as Python (imported here:
it loads the `launch` libraries only inside generate_launch_description). Checked: format 3,
build type ament_cargo, name/version/license equal to the Cargo package's (cargo-ament-build
installs under the Cargo name), every ROS package the example controllers import is an
exec_depend, the files the launch file needs are installed to share/, and each controller's
launch resolves to a scenario the simulator accepts (`vessel-sim check`) in the namespace the
controller is started in. The colcon build itself: tools/colcon_check.sh (docs/see-it.md)."""

import ast
import importlib.util
import pathlib
import subprocess
import sys
import tomllib

import pytest
import yaml
from catkin_pkg.package import parse_package

from conftest import sim_binary

REPO = pathlib.Path(__file__).resolve().parents[2]
CARGO = tomllib.loads((REPO / "Cargo.toml").read_text())


def launch_module():
    spec = importlib.util.spec_from_file_location("vessel_sim_launch", REPO / "launch" / "vessel_sim.launch.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_package_xml_as_colcon_reads_it():
    pkg = parse_package(REPO / "package.xml")
    pkg.validate()  # raises InvalidPackage
    assert pkg.package_format == 3
    assert pkg.get_build_type() == "ament_cargo"
    c = CARGO["package"]
    assert (pkg.name, pkg.version) == (c["name"], c["version"])
    assert [str(x) for x in pkg.licenses] == [c["license"]]
    # Every ROS package an example controller (or the launch file) imports is an exec_depend.
    ros_pkgs = {"rclpy", "std_msgs", "std_srvs", "geometry_msgs", "nav_msgs", "sensor_msgs", "launch", "launch_ros",
                "visualization_msgs", "rosgraph_msgs", "tf2_msgs", "diagnostic_msgs"}
    imported = set()
    for f in [*REPO.glob("examples/*.py"), *REPO.glob("examples/*/*.py"), REPO / "launch" / "vessel_sim.launch.py"]:
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                imported.add(node.module.split(".")[0])
            elif isinstance(node, ast.Import):
                imported.update(a.name.split(".")[0] for a in node.names)
    needed = imported & ros_pkgs
    assert {"rclpy", "launch", "launch_ros"} <= needed
    assert needed <= {d.name for d in pkg.exec_depends}, needed - {d.name for d in pkg.exec_depends}


def test_cargo_installs_what_the_launch_file_needs():
    share = CARGO["package"]["metadata"]["ros"]["install_to_share"]
    assert {"launch", "examples", "config"} <= set(share)
    assert all((REPO / d).is_dir() for d in share)
    mod = launch_module()
    bins = {b["name"]: b for b in CARGO["bin"]}
    assert mod.PACKAGE == CARGO["package"]["name"] and mod.EXECUTABLE in bins
    # cargo-ament-build installs a binary only when --features names its required features.
    # The colcon workspace's build line is documented in docs/see-it.md.
    see_it = (REPO / "docs" / "see-it.md").read_text()
    for feature in bins[mod.EXECUTABLE].get("required-features", []):
        assert f"colcon build --cargo-args --release --features {feature}" in see_it


@pytest.mark.parametrize("controller", ["otter_autopilot", "supply_dp", "remus_autopilot"])
def test_launch_with_each_controller(controller, binary):
    mod = launch_module()
    (sim_name, sim), (ctl_name, ctl) = mod.processes(controller=controller, controller_params="heading_deg:=60.0")
    assert sim[0] is None and sim[1] == "run" and ctl_name == controller
    scenario = pathlib.Path(sim[2])
    assert scenario.is_file()
    ns = yaml.safe_load(scenario.read_text())["ros"]["namespace"]
    assert ctl[1] == str(REPO / "examples" / controller / "node.py") and pathlib.Path(ctl[1]).is_file()
    assert ctl[2:] == ["--ros-args", "-r", f"__ns:={ns}", "-p", "use_sim_time:=true", "-p", "heading_deg:=60.0"]
    # The simulator accepts the scenario, and serves the namespace the controller is started in.
    out = subprocess.run([str(binary), "check", *sim[2:]], capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stderr
    assert f"node {ns}/vessel_sim " in out.stdout


def test_launch_arguments():
    mod = launch_module()
    assert mod.processes() == [("vessel_sim", [None, "run"])]  # the embedded default scenario
    (_, sim), (_, ctl) = mod.processes(namespace="/boat", controller="otter_autopilot", binary="/x/vessel-sim")
    assert sim[0] == "/x/vessel-sim" and sim[-3:] == ["--ros-args", "-r", "__ns:=/boat"]
    assert ctl[0] == sys.executable and "__ns:=/boat" in ctl
    with pytest.raises(ValueError, match="controller:=bogus"):
        mod.processes(controller="bogus")
    # ros2 launch sees these arguments, with these defaults.
    tree = ast.parse((REPO / "launch" / "vessel_sim.launch.py").read_text())
    assert any(isinstance(n, ast.FunctionDef) and n.name == "generate_launch_description" for n in tree.body)
    assert set(mod.ARGUMENTS) == {"scenario", "namespace", "controller", "controller_params", "binary"}
    assert mod.ARGUMENTS["controller"][0] == "none"
    assert not any(isinstance(n, (ast.Import, ast.ImportFrom)) and "launch" in ast.unparse(n) for n in tree.body), \
        "launch imports stay inside generate_launch_description"
    assert sim_binary().name == mod.EXECUTABLE
