"""The main loop of the example rclpy nodes: spin until Ctrl-C (SIGINT) or SIGTERM, then end
cleanly (exit code 0, no traceback).

rclpy's own signal handlers shut the context down from another thread, which races with the
executor: measured with rclpy 7.1 (Jazzy), about one SIGTERM in ten was lost (the node spun on)
or came between the executor's context check and its wait (an RCLError traceback). So the
nodes take the signals themselves: the handler sets a flag, and the loop, which waits at most
0.1 s at a time, ends on it between callbacks."""

import signal

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

WAIT_S = 0.1  # the longest a signal waits for the loop to see it


def spin_until_signal(make_node):
    """Init rclpy from the command line (`--ros-args ...`), spin `make_node()` until a signal."""
    received = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda signum, _frame: received.append(signum))
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = make_node()
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        while not received:
            executor.spin_once(timeout_sec=WAIT_S)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
