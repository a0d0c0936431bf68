//! The ROS 2 node over ros2-client/RustDDS: messages, frames, names and QoS, the command
//! inbox, services and parameters, and the fixed-rate loop with its modes.

pub mod args;
pub mod commands;
pub mod diagnostics;
pub mod fleet_host;
pub mod frames;
pub mod host;
pub mod launch;
pub mod lockstep_wait;
pub mod markers;
pub mod messages;
pub mod node;
pub mod outbox;
pub mod parameters;
pub mod plan;
pub mod robot_description;
pub mod rosout;
pub mod sensors;
pub mod services;
pub mod sim_host;
pub mod status;
pub mod subscriptions;
pub mod tick_loop;
pub mod tick_messages;
pub mod topics;
pub mod vessel;
