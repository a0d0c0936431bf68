# geometry_msgs/msg/WrenchStamped on <ns>/cmd_wrench_stamped: the same wrench, stamped.
# In lockstep mode the stamp says which tick it answers: the stamp of the odom (or /clock)
# it was computed from. Outside lockstep the stamp is not used.
header: {stamp: {sec: 0, nanosec: 0}, frame_id: base_link}
wrench:
  force: {x: 50.0, y: 0.0, z: 0.0}
  torque: {x: 0.0, y: 0.0, z: 5.0}
