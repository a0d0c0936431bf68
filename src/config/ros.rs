//! OWNER: ROS node (issue 4): the scenario's ros section.
