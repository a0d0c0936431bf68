//! The pure physics: no I/O, no async, no allocation inside a step.

pub mod environment;
pub mod fins;
pub mod integrator;
pub mod kinematics;
pub mod rng;
pub mod sensors;
pub mod simulator;
pub mod thrusters;
pub mod vessel;
pub mod world;

/// 6-vector of generalized quantities (eta, nu, tau), NED/FRD, SI.
pub type Vector6 = nalgebra::Vector6<f64>;
/// 3-vector (positions, velocities, forces), SI.
pub type Vector3 = nalgebra::Vector3<f64>;
/// 6x6 matrix (mass, damping, restoring), SI.
pub type Matrix6 = nalgebra::Matrix6<f64>;
/// 3x3 matrix (rotations, inertia), SI.
pub type Matrix3 = nalgebra::Matrix3<f64>;
