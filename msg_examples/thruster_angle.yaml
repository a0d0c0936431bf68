# std_msgs/msg/Float64 on <ns>/thrusters/<name>/angle (azimuth thrusters only): the azimuth
# angle about body z, rad, in the published body convention (FLU: positive turns the thrust
# toward port; FRD with `ros.frames: ned_frd`: positive toward starboard).
data: 0.5
