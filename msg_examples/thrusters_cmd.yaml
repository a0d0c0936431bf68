# std_msgs/msg/Float64MultiArray on <ns>/thrusters/cmd: one shaft-speed command (rad/s) per
# thruster in the vessel file's order (the Otter: port, starboard), optionally followed by
# one azimuth angle (rad) per azimuth thruster, in file order. Any other length is dropped.
# In lockstep, layout.dim[0].label = "stamp=<sec>.<nanosec, 9 digits>" says which tick it answers.
layout:
  dim: [{label: "stamp=0.000000000", size: 2, stride: 2}]
  data_offset: 0
data: [80.0, 80.0]
