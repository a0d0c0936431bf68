"""The main loop of the example rclpy nodes: spin until Ctrl-C (SIGINT) or SIGTERM, then end
cleanly, without a traceback. rclpy's signal handlers shut the context down on either signal;
`rclpy.spin` then raises ExternalShutdownException (or KeyboardInterrupt for a SIGINT that
arrives outside rclpy's wait), both the normal way out of a node's life."""

import rclpy
from rclpy.executors import ExternalShutdownException


def spin_until_signal(make_node):
    """Init rclpy from the command line (`--ros-args ...`), spin `make_node()`, exit 0 on a signal."""
    rclpy.init()
    node = make_node()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
