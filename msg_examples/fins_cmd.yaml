# std_msgs/msg/Float64MultiArray on <ns>/fins/cmd: one deflection (rad) per fin in the vessel
# file's order (the REMUS 100: rudder, stern_planes), positive as each fin's lift_direction
# says (the same in ENU/FLU and NED/FRD). Any other length is dropped. In lockstep,
# layout.dim[0].label = "stamp=<sec>.<nanosec, 9 digits>" says which tick it answers.
layout:
  dim: [{label: "stamp=0.000000000", size: 2, stride: 2}]
  data_offset: 0
data: [0.1, -0.05]
