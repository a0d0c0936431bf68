//! vessel-sim command line: `run` the ROS 2 node (default), `batch` a scenario to CSV,
//! `check` a scenario file.
//!

use std::path::PathBuf;

use vessel_sim::io::ros::{args, launch, node};

const USAGE: &str = "\
usage: vessel-sim [run] [SCENARIO.yaml] [--csv FILE] [--record FILE.mcap] [--ros-args ...]   run the ROS 2 node (default scenario if none; --csv: the batch columns every tick)
       vessel-sim check SCENARIO.yaml [--ros-args ...]     validate a scenario and print what would run
       vessel-sim batch ...                                headless run to CSV, .npy or MCAP
       vessel-sim sweep SWEEP.yaml ... | sweep merge ...    Monte Carlo sweeps (open or closed loop) and their summary
       vessel-sim vessel clarke83 --length-m L --beam-m B --draft-m T --block-coefficient Cb [--speed-mps U] [--name N] [--out FILE]
                                                           a vessel file for a ship from its main dimensions
ROS arguments: -r __ns:=/ns  -r __node:=name  -r from:=to  -p name:=value  --params-file FILE
               --log-level LEVEL
";

fn main() {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let code = match argv.first().map(String::as_str) {
        Some("batch") => match vessel_sim::io::batch::main(&argv[1..]) {
            Ok(()) => 0,
            Err(e) => {
                eprintln!("vessel-sim batch: {e}");
                2
            }
        },
        Some("sweep") => match vessel_sim::io::sweep::main(&argv[1..]) {
            Ok(code) => code,
            Err(e) => {
                eprintln!("vessel-sim sweep: {e}");
                2
            }
        },
        Some("vessel") => match vessel_sim::io::vessel_file::main(&argv[1..]) {
            Ok(()) => 0,
            Err(e) => {
                eprintln!("vessel-sim vessel: {e}");
                2
            }
        },
        Some("-h") | Some("--help") | Some("help") => {
            println!("{USAGE}");
            0
        }
        Some("check") => run_or_check(&argv[1..], true),
        Some("run") => run_or_check(&argv[1..], false),
        _ => run_or_check(&argv, false),
    };
    std::process::exit(code);
}

fn run_or_check(argv: &[String], check: bool) -> i32 {
    let (ros_args, mut rest) = match args::parse(argv) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("vessel-sim: {e}\n{USAGE}");
            return 2;
        }
    };
    // `--ros-args --log-level LEVEL` wins over RUST_LOG (default info).
    if let Some(level) = &ros_args.log_level {
        std::env::set_var("RUST_LOG", level.to_lowercase());
    } else if std::env::var_os("RUST_LOG").is_none() {
        std::env::set_var("RUST_LOG", "info");
    }
    env_logger_init();
    // `--csv FILE`: the batch table's columns every tick (closed-loop sweeps).
    let csv = match vessel_sim::io::sweep::record::take_csv_option(&mut rest) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("vessel-sim: {e}\n{USAGE}");
            return 2;
        }
    };
    // `--record FILE.mcap`: what the node publishes, into a rosbag2 MCAP file as well.
    if let Some(i) = rest.iter().position(|a| a == "--record") {
        let Some(file) = rest.get(i + 1).cloned() else {
            eprintln!("vessel-sim: --record needs a file\n{USAGE}");
            return 2;
        };
        rest.drain(i..=i + 1);
        if !check {
            if let Err(e) = vessel_sim::io::output::recorder::record_node_to(file.as_ref()) {
                eprintln!("vessel-sim: {e}");
                return 2;
            }
        }
    }
    if rest.iter().any(|a| a == "-h" || a == "--help") {
        println!("{USAGE}");
        return 0;
    }
    if rest.len() > 1 || rest.first().is_some_and(|a| a.starts_with('-')) {
        eprintln!("vessel-sim: unexpected arguments {rest:?}\n{USAGE}");
        return 2;
    }
    if check && rest.is_empty() {
        eprintln!("vessel-sim check: which scenario file?\n{USAGE}");
        return 2;
    }
    let path = rest.first().map(PathBuf::from);
    // A scenario with `vessels:`: the fleet in one node.
    if let Some(p) = path.as_deref().filter(|p| launch::is_fleet(p)) {
        return launch::run_fleet(p, ros_args, check, csv.is_some());
    }
    let loaded = match launch::load(path.as_deref(), ros_args) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("vessel-sim: {e}");
            return 2;
        }
    };
    if check {
        println!("{}", loaded.summary);
        println!("ok");
        return 0;
    }
    eprintln!("{}\n{}", loaded.summary, loaded.banner);
    let host = match vessel_sim::io::sweep::record::host(loaded.host, csv.as_deref()) {
        Ok(h) => h,
        Err(e) => {
            eprintln!("vessel-sim: {e}");
            return 2;
        }
    };
    match node::run(host, loaded.settings) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("vessel-sim: {e}");
            1
        }
    }
}

/// A minimal stderr logger for the `log` facade (no extra crate): level from RUST_LOG's
/// first entry, `rustdds` and `ros2_client` quieter unless named.
fn env_logger_init() {
    struct L {
        level: log::LevelFilter,
    }
    impl log::Log for L {
        fn enabled(&self, m: &log::Metadata) -> bool {
            let t = m.target();
            if t.starts_with("rustdds") {
                return m.level() <= log::Level::Error;
            }
            if t.starts_with("ros2_client") {
                return m.level() <= log::Level::Warn;
            }
            m.level() <= self.level
        }
        fn log(&self, r: &log::Record) {
            if self.enabled(r.metadata()) {
                eprintln!("[{} {}] {}", r.level(), r.target(), r.args());
                vessel_sim::io::ros::rosout::forward(r);
            }
        }
        fn flush(&self) {}
    }
    let spec = std::env::var("RUST_LOG").unwrap_or_default();
    let level = spec
        .split(',')
        .find(|s| !s.contains('='))
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(log::LevelFilter::Info);
    if log::set_boxed_logger(Box::new(L { level })).is_ok() {
        log::set_max_level(level);
    }
}
