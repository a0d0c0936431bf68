//! vessel-sim: Fossen's 6-DOF marine-craft model with wind, waves and currents,
//! as a pure library (`model`), its configuration (`config`) and a thin I/O layer
//! (`io`: ROS 2 node, headless batch runs).
//!
//! Conventions inside the library: NED world frame, FRD body frame with origin CO,
//! SI units, radians. ENU/FLU (REP 103) appears only in `io::ros`.

pub mod config;
pub mod io;
pub mod model;
