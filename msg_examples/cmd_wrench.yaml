# geometry_msgs/msg/Wrench on <ns>/cmd_wrench: tau at CO in the body frame (FLU by default:
# x ahead, y to port, z up; FRD with `ros.frames: ned_frd`). N and N m.
force: {x: 50.0, y: 0.0, z: 0.0}
torque: {x: 0.0, y: 0.0, z: 5.0}
