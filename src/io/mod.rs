//! The thin I/O layer over the model: ROS 2 node, headless batch runs.

pub mod batch;
#[cfg(feature = "ros")]
pub mod ros;
pub mod timeline;
pub mod vessel_file;
