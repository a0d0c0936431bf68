//! vessel-sim command line: `run` the ROS 2 node (default), `batch` a scenario to CSV,
//! `check` a scenario file.
//!
//! OWNER: ROS node (issue 4) for `run` and `check`; dynamics core for `batch`.

fn main() {
    eprintln!("vessel-sim: not built yet");
    std::process::exit(2);
}
