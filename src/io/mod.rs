//! The thin I/O layer over the model: ROS 2 node, headless batch runs.

pub mod batch;
pub mod cli;
pub mod fleet_batch;
pub mod fleet_timeline;
pub mod output;
#[cfg(feature = "ros")]
pub mod ros;
pub mod sweep;
pub mod timeline;
pub mod vessel_file;
