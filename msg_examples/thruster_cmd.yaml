# std_msgs/msg/Float64 on <ns>/thrusters/<name>/cmd: that thruster's shaft speed, rad/s
# (the vessel file's unit), e.g. /otter/thrusters/port/cmd.
data: 80.0
