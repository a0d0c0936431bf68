# std_msgs/msg/Float64 on <ns>/fins/<name>/cmd: that fin's deflection, rad, held within its
# max_angle_deg; e.g. /remus/fins/rudder/cmd (positive: lift to port at the tail, a turn
# to starboard).
data: 0.1
