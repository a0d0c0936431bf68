//! vessel-sim command line: `run` the ROS 2 node (default), `check` a scenario, `batch` a
//! scenario to CSV, .npy or MCAP, `sweep`s, `vessel` files; `-h`/`--help` for each
//! (`help COMMAND` too), `-V`/`--version`. rcl's `--ros-args` block goes to `args::parse`
//! as it is.

use std::path::{Path, PathBuf};

use vessel_sim::io::cli;
use vessel_sim::io::ros::{args, launch, node};

fn main() {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    std::process::exit(dispatch(&argv));
}

/// `vessel-sim <version> (ROS 2 <distribution>)`: the distribution the node speaks, fixed
/// by the build's feature (`jazzy`, or `humble`).
fn version_line() -> String {
    format!(
        "vessel-sim {} (ROS 2 {})",
        env!("CARGO_PKG_VERSION"),
        ros2_client::COMPILED_ROS_DISTRO
    )
}

/// The help of `command` (`batch`, `sweep merge`...), or None for no such command.
fn help_of(command: &[&str]) -> Option<String> {
    use vessel_sim::io::{batch, sweep, vessel_file};
    Some(match command {
        [] => cli::top_help(&version_line()),
        ["run", ..] => cli::run_help(),
        ["check", ..] => cli::check_help(),
        ["batch", ..] => batch::help(),
        ["sweep", "merge", ..] => cli::merge_help(sweep::USAGE),
        ["sweep", ..] => cli::sweep_help(sweep::USAGE),
        ["vessel", "clarke83", ..] => cli::clarke83_help(vessel_file::USAGE),
        ["vessel", ..] => cli::vessel_help(vessel_file::USAGE),
        ["help", ..] => cli::top_help(&version_line()),
        _ => return None,
    })
}

fn print_help(command: &[&str]) -> i32 {
    match help_of(command) {
        Some(text) => {
            print!("{text}");
            0
        }
        None => {
            eprintln!("vessel-sim help: {}", unknown_command(command[0]));
            2
        }
    }
}

fn unknown_command(name: &str) -> String {
    let hint = cli::closest(name, cli::COMMANDS.iter().copied())
        .map(|c| format!("\n  did you mean '{c}'?"))
        .unwrap_or_default();
    format!(
        "unknown command '{name}' (the commands: {}){hint}\n  see 'vessel-sim --help'",
        cli::COMMANDS.join(", ")
    )
}

/// The exit code of the command line `argv` (after the program's name).
fn dispatch(argv: &[String]) -> i32 {
    let words: Vec<&str> = argv.iter().map(String::as_str).collect();
    match words.first().copied() {
        Some("-V") | Some("--version") => {
            println!("{}", version_line());
            0
        }
        Some("-h") | Some("--help") => print_help(&[]),
        Some("help") => print_help(&words[1..]),
        Some("batch") => {
            if cli::wants_help(&argv[1..]) {
                return print_help(&["batch"]);
            }
            match vessel_sim::io::batch::main(&argv[1..]) {
                Ok(()) => 0,
                Err(e) => {
                    eprintln!("vessel-sim batch: {e}");
                    2
                }
            }
        }
        Some("sweep") => {
            if cli::wants_help(&argv[1..]) {
                return print_help(&words[..words.len().min(2)]);
            }
            match vessel_sim::io::sweep::main(&argv[1..]) {
                Ok(code) => code,
                Err(e) => {
                    eprintln!("vessel-sim sweep: {e}");
                    2
                }
            }
        }
        Some("vessel") => {
            if cli::wants_help(&argv[1..]) {
                return print_help(&words[..words.len().min(2)]);
            }
            match vessel_sim::io::vessel_file::main(&argv[1..]) {
                Ok(()) => 0,
                Err(e) => {
                    eprintln!("vessel-sim vessel: {e}");
                    2
                }
            }
        }
        Some("check") => run_or_check(&argv[1..], true),
        Some("run") => run_or_check(&argv[1..], false),
        // A word that is no file and close to a command is a mistyped command, not a
        // scenario to run.
        Some(w)
            if !w.starts_with('-')
                && !Path::new(w).exists()
                && cli::closest(w, cli::COMMANDS.iter().copied()).is_some() =>
        {
            eprintln!("vessel-sim: {}", unknown_command(w));
            2
        }
        _ => run_or_check(argv, false),
    }
}

/// `run` and `check`'s own arguments (the ROS arguments apart).
#[derive(Debug, Default)]
struct RunArgs {
    scenario: Option<String>,
    duration_s: Option<f64>,
    csv: Option<PathBuf>,
    record: Option<PathBuf>,
}

impl RunArgs {
    fn parse(command: &str, rest: &[String]) -> Result<RunArgs, String> {
        let mut a = RunArgs::default();
        let mut it = rest.iter();
        while let Some(arg) = it.next() {
            match arg.as_str() {
                "--duration" => {
                    let v = cli::value(command, arg, "SECONDS", &mut it)?;
                    let d: f64 = v
                        .parse()
                        .map_err(|_| format!("--duration: expected seconds, got `{v}`"))?;
                    if !(d.is_finite() && d > 0.0) {
                        return Err(format!("--duration: expected a time > 0, got {d}"));
                    }
                    a.duration_s = Some(d);
                }
                // `--csv FILE`: the batch table's columns every tick (closed-loop sweeps).
                "--csv" => {
                    let v = cli::value(command, arg, "FILE.csv", &mut it)?;
                    cli::check_extension("--csv", &v, &["csv"], "it writes").map_err(|e| {
                        format!("{e} (.npy or .mcap: `vessel-sim batch`, --record FILE.mcap)")
                    })?;
                    a.csv = Some(PathBuf::from(v));
                }
                // `--record FILE.mcap`: what the node publishes, into a rosbag2 MCAP file too.
                "--record" => {
                    let v = cli::value(command, arg, "FILE.mcap", &mut it)?;
                    cli::check_extension("--record", &v, &["mcap"], "it writes")
                        .map_err(|e| format!("{e} (the batch table: --csv FILE.csv)"))?;
                    a.record = Some(PathBuf::from(v));
                }
                s if s.starts_with('-') && s.len() > 1 => {
                    let help = if command == "check" {
                        cli::check_help()
                    } else {
                        cli::run_help()
                    };
                    return Err(cli::unexpected(command, s, &cli::options_in(&help)));
                }
                s => {
                    if let Some(first) = &a.scenario {
                        return Err(cli::extra_positional(command, s, "SCENARIO", first));
                    }
                    a.scenario = Some(s.to_string());
                }
            }
        }
        Ok(a)
    }
}

fn run_or_check(argv: &[String], check: bool) -> i32 {
    let command = if check { "check" } else { "run" };
    let (ros_args, rest) = match args::parse(argv) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("vessel-sim: {e}\n  {}", cli::see_help(command));
            return 2;
        }
    };
    if cli::wants_help(&rest) {
        return print_help(&[command]);
    }
    let a = match RunArgs::parse(command, &rest) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("vessel-sim: {e}");
            return 2;
        }
    };
    env_logger_init(&ros_args);
    if check && a.scenario.is_none() {
        eprintln!(
            "vessel-sim check: which scenario? give SCENARIO.yaml, or `default` for the embedded one\n  {}",
            cli::see_help("check")
        );
        return 2;
    }
    if let (Some(file), false) = (&a.record, check) {
        if let Err(e) = vessel_sim::io::output::recorder::record_node_to(file) {
            eprintln!("vessel-sim: {e}");
            return 2;
        }
    }
    // `default` (when no file of that name is there): the embedded default scenario.
    let path = a
        .scenario
        .as_deref()
        .filter(|s| *s != "default" || Path::new(s).exists())
        .map(PathBuf::from);
    // A scenario with `vessels:`: the fleet in one node.
    if let Some(p) = path.as_deref().filter(|p| launch::is_fleet(p)) {
        return launch::run_fleet(p, ros_args, a.duration_s, check, a.csv.is_some());
    }
    let loaded = match launch::load(path.as_deref(), ros_args, a.duration_s) {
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
    let host = match vessel_sim::io::sweep::record::host(loaded.host, a.csv.as_deref()) {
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

/// The `log` crate's level for an rcl severity (`fatal`: error, the most severe it has;
/// `unset`: the default, info).
fn level_filter(rcl: &str) -> log::LevelFilter {
    match rcl {
        "debug" => log::LevelFilter::Debug,
        "warn" => log::LevelFilter::Warn,
        "error" | "fatal" => log::LevelFilter::Error,
        _ => log::LevelFilter::Info,
    }
}

/// A minimal stderr logger for the `log` facade (no extra crate). The default level is
/// `--ros-args --log-level LEVEL`, else RUST_LOG's first bare entry, else info; a logger's
/// own level is `--log-level name:=LEVEL` (rcl's `a.b` names the target `a::b` and those
/// under it) or RUST_LOG's `target=level`; `rustdds` and `ros2_client` are quieter unless
/// named. ros2-client's warning that ROS_DISTRO is not set is not shown: the distribution
/// is fixed by the build (`--version` says which); a ROS_DISTRO that disagrees still is.
fn env_logger_init(ros_args: &args::RosArgs) {
    struct L {
        level: log::LevelFilter,
        /// (target prefix, level), the longest prefix first.
        targets: Vec<(String, log::LevelFilter)>,
        ros_distro_set: bool,
    }
    impl log::Log for L {
        fn enabled(&self, m: &log::Metadata) -> bool {
            let t = m.target();
            if t == "ros2_client::distributions"
                && m.level() == log::Level::Warn
                && !self.ros_distro_set
            {
                return false;
            }
            let under = |p: &str| t == p || t.strip_prefix(p).is_some_and(|r| r.starts_with("::"));
            if let Some((_, level)) = self.targets.iter().find(|(p, _)| under(p)) {
                return m.level() <= *level;
            }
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
    let level = match &ros_args.log_level {
        Some(l) => level_filter(l),
        None => spec
            .split(',')
            .find(|s| !s.contains('='))
            .and_then(|s| s.trim().parse().ok())
            .unwrap_or(log::LevelFilter::Info),
    };
    let mut targets: Vec<(String, log::LevelFilter)> = spec
        .split(',')
        .filter_map(|s| s.split_once('='))
        .filter_map(|(t, l)| Some((t.trim().to_string(), l.trim().parse().ok()?)))
        .collect();
    // The command line's named levels win over RUST_LOG's.
    for (name, l) in ros_args.logger_levels.iter().rev() {
        targets.insert(0, (name.replace('.', "::"), level_filter(l)));
    }
    targets.sort_by_key(|(p, _)| std::cmp::Reverse(p.len()));
    let max = targets
        .iter()
        .map(|(_, l)| *l)
        .chain([level])
        .max()
        .unwrap_or(level);
    let logger = L {
        level,
        targets,
        ros_distro_set: std::env::var_os("ROS_DISTRO").is_some(),
    };
    if log::set_boxed_logger(Box::new(logger)).is_ok() {
        log::set_max_level(max);
    }
}
