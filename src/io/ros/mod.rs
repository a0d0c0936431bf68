//! OWNER: ROS node (issue 4).
