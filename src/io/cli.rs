//! The command line's conventions, shared by every subcommand (those of cargo and ripgrep):
//! `-h`/`--help` prints the command's help on stdout and exits 0; an argument the command
//! does not take is named, with the closest option it does take and where its help is; an
//! option without its value is named; an output file's extension must be one the command
//! writes. Errors are one message for the caller to print after `vessel-sim[ COMMAND]: `.

use std::path::Path;

/// The subcommands, for `vessel-sim help COMMAND` and a mistyped command's suggestion.
pub const COMMANDS: &[&str] = &["run", "check", "batch", "sweep", "vessel", "help"];

const EXIT_NODE: &str =
    "Exit codes: 0 the run ended (its duration reached, or Ctrl-C); 1 the node failed while
running; 2 bad arguments or a bad scenario (the reason on stderr, nothing started).";

/// What `vessel-sim --help` prints: the commands, the options every user needs.
pub fn top_help(version_line: &str) -> String {
    format!(
        "{version_line}
A 6-DOF marine craft simulator (Fossen's model) as a ROS 2 node, for testing controllers.

Usage: vessel-sim [run] [SCENARIO] [OPTIONS] [--ros-args ...]
       vessel-sim COMMAND [ARGS]

Commands:
  run              run the ROS 2 node (the default command; SCENARIO defaults to `default`)
  check            validate a scenario and print what would run
  batch            a headless run to CSV, .npy or MCAP, as fast as the CPU allows
  sweep            Monte Carlo sweeps (open or closed loop) and their summary table
  sweep merge      the summary tables of a sweep's shards merged into one
  vessel clarke83  a vessel file for a ship from its main dimensions
  help [COMMAND]   this help, or a command's (as `vessel-sim COMMAND --help`)

Options:
  -h, --help       print this help
  -V, --version    print the version and the ROS 2 distribution built for

SCENARIO is a scenario file (YAML) or `default`, the embedded default scenario.
Exit codes: 0 success; 1 the node failed while running; 2 bad arguments or configuration.
"
    )
}

/// The ROS arguments, rcl's grammar (`vessel-sim run --help`, `check --help`).
const ROS_ARGS_HELP: &str = "ROS arguments (rcl's grammar: after --ros-args, up to a `--`):
  -r, --remap [node:]from:=to    remap a topic or service name; __ns:=/ns sets the namespace,
                                 __node:=name the node's name
  -p, --param name:=value        set a parameter (a YAML value: 3, 2.5, true, text, [1, 2])
  --params-file FILE             parameters from a ROS 2 parameters file (/** and this node's sections)
  --log-level [name:=]LEVEL      debug, info, warn, error or fatal (any case); name:=LEVEL for one
                                 logger (e.g. rustdds:=warn); RUST_LOG when not given
  -e, --enclave X, --enable-rosout-logs, --disable-rosout-logs, --enable-stdout-logs,
  --disable-stdout-logs          accepted, without effect";

/// What `vessel-sim run --help` prints.
pub fn run_help() -> String {
    format!(
        "vessel-sim run: run the ROS 2 node on a scenario (the default command: `vessel-sim FILE.yaml` is
`vessel-sim run FILE.yaml`).

Usage: vessel-sim [run] [SCENARIO] [--duration SECONDS] [--csv FILE.csv] [--record FILE.mcap] [--ros-args ...]

Arguments:
  SCENARIO             a scenario file (YAML, one vessel or a fleet), or `default`: the embedded default
                       scenario, also when none is given

Options:
  --duration SECONDS   stop after SECONDS of simulated time (instead of simulation.duration_s)
  --csv FILE.csv       also write the batch table's columns every tick (one vessel; closed-loop sweeps)
  --record FILE.mcap   also record what the node publishes into a rosbag2 MCAP file
  -h, --help           print this help

{ROS_ARGS_HELP}

{EXIT_NODE}
"
    )
}

/// What `vessel-sim check --help` prints.
pub fn check_help() -> String {
    format!(
        "vessel-sim check: validate a scenario with the ROS arguments and print what would run; nothing is
started (no DDS participant).

Usage: vessel-sim check SCENARIO [--duration SECONDS] [--csv FILE.csv] [--record FILE.mcap] [--ros-args ...]

Arguments:
  SCENARIO             a scenario file (YAML, one vessel or a fleet), or `default`: the embedded default

Options:
  --duration SECONDS   as `run --duration`: the summary's run length
  --csv FILE.csv       as `run`: checked, not written
  --record FILE.mcap   as `run`: checked, not written
  -h, --help           print this help

{ROS_ARGS_HELP}

Exit codes: 0 valid (the summary, then `ok`, on stdout); 2 not (the reason on stderr).
"
    )
}

/// What `vessel-sim sweep --help` prints (`usage`: the sweep's usage lines).
pub fn sweep_help(usage: &str) -> String {
    format!(
        "vessel-sim sweep: one scenario over the product of its axes (seeds, any key as a list or a range)
and per-run random draws, as independent deterministic runs on all cores; one output per run and a
summary table of metrics, one row per run.

{usage}

Arguments:
  SWEEP.yaml           the sweep file (its scenario, axes, draws, metrics, outputs)

Options:
  -j, --jobs N         runs at once (default: the cores; a closed loop: at most its domain ids)
  --shard I/N          only the runs with id % N == I - 1 (N machines, then `sweep merge`)
  -o, --out DIR        the folder of the outputs and summary.csv (default: SWEEP-runs)
  --run ID[,ID...]     only these runs (reproduces a row's output bit for bit)
  --list               print the runs' ids and parameters, run nothing
  -q, --quiet          no progress on stderr
  -h, --help           print this help

Exit codes: 0 the summary written (runs that failed are rows with status failed or timeout);
2 bad arguments or a bad sweep file.
"
    )
}

/// What `vessel-sim sweep merge --help` prints.
pub fn merge_help(usage: &str) -> String {
    format!(
        "vessel-sim sweep merge: the summary tables of a sweep's shards as one table, every run once,
sorted by run id.

{usage}

Arguments:
  SUMMARY.csv ...      the shards' summary tables (summary-I-of-N.csv)

Options:
  -o, --out FILE       where to write (default: standard output)
  --partial            merge what there is when runs are missing (else refused)
  -h, --help           print this help

Exit codes: 0 merged; 2 bad arguments, unreadable or inconsistent tables, or runs missing.
"
    )
}

/// What `vessel-sim vessel --help` prints.
pub fn vessel_help(clarke83_usage: &str) -> String {
    format!(
        "vessel-sim vessel: write a vessel file.

Usage: vessel-sim vessel GENERATOR [ARGS]

Generators:
  clarke83    a complete, commented vessel file for a ship known by its main dimensions
              (`vessel-sim vessel clarke83 --help`)

{clarke83_usage}

Options:
  -h, --help  print this help

Exit codes: 0 written; 2 bad arguments (the reason on stderr).
"
    )
}

/// What `vessel-sim vessel clarke83 --help` prints.
pub fn clarke83_help(usage: &str) -> String {
    format!(
        "vessel-sim vessel clarke83: a complete, commented vessel file for a ship known only by its main
dimensions: surge, sway and yaw from Clarke, Gedling and Hine's (1983) linear manoeuvring model at the
design speed; heave, roll, pitch, the rudder and the propeller sized from the dimensions.

{usage}

Options:
  --length-m L             length between perpendiculars, m (1 to 500)
  --beam-m B               beam, m (0.2 to 150)
  --draft-m T              draft, m (0.05 to 30)
  --block-coefficient Cb   block coefficient (0.3 to 0.95)
  --speed-mps U            design speed, m/s (default: Froude number 0.2, U = 0.2 sqrt(g L))
  --name NAME              the vessel's name (default clarke83_ship)
  --out FILE               where to write (default: standard output)
  -h, --help               print this help

Exit codes: 0 written; 2 bad arguments or dimensions out of range.
"
    )
}

/// `-h` or `--help` among `args` (up to a `--` or a `--ros-args` block, whose arguments
/// belong to others).
pub fn wants_help(args: &[String]) -> bool {
    args.iter()
        .take_while(|a| *a != "--" && *a != "--ros-args")
        .any(|a| a == "-h" || a == "--help")
}

/// Where the help of `command` is (`run`, `batch`, `sweep merge`...).
pub fn see_help(command: &str) -> String {
    format!("see 'vessel-sim {command} --help'")
}

/// `arg`, which `command` does not take: named, with the closest of `options` when one is
/// close enough to be what was meant, and where the help is.
pub fn unexpected(command: &str, arg: &str, options: &[&str]) -> String {
    let option = arg.split_once('=').map_or(arg, |(name, _)| name);
    let hint = if option.starts_with('-') {
        closest(option, options.iter().copied())
            .map(|o| format!("\n  did you mean '{o}'?"))
            .unwrap_or_default()
    } else {
        String::new()
    };
    format!(
        "unexpected argument '{arg}' for '{command}'{hint}\n  {}",
        see_help(command)
    )
}

/// A second positional argument where `command` takes one (`what`, already `first`).
pub fn extra_positional(command: &str, arg: &str, what: &str, first: &str) -> String {
    format!(
        "unexpected argument '{arg}' for '{command}' ({what} is '{first}'; one only)\n  {}",
        see_help(command)
    )
}

/// The value after option `name` (`what` it is, for the message, if not empty), taken from `it`: missing,
/// or another option in its place (`--out --every 5`), is an error naming the option.
pub fn value<'a>(
    command: &str,
    name: &str,
    what: &str,
    it: &mut impl Iterator<Item = &'a String>,
) -> Result<String, String> {
    match it.next() {
        Some(v) if !v.starts_with("--") => Ok(v.clone()),
        got => Err(format!(
            "{name} needs a value{}{}\n  {}",
            if what.is_empty() {
                String::new()
            } else {
                format!(" ({what})")
            },
            got.map(|v| format!(", got the option '{v}'"))
                .unwrap_or_default(),
            see_help(command)
        )),
    }
}

/// The long options a help text names (`--out`, `--every`...), each once, in its order: the
/// options a command takes are those its help documents.
pub fn options_in(help: &str) -> Vec<&str> {
    let mut out: Vec<&str> = Vec::new();
    for (i, _) in help.match_indices("--") {
        let rest = &help[i + 2..];
        let len = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
            .unwrap_or(rest.len());
        let name = &help[i..i + 2 + len];
        let preceded_by_word = help[..i]
            .chars()
            .next_back()
            .is_some_and(|c| c.is_ascii_alphanumeric() || c == '-');
        if len > 0 && !preceded_by_word && !out.contains(&name) {
            out.push(name);
        }
    }
    out
}

/// `path`'s extension, lowercase, when it has one.
pub fn extension(path: &str) -> Option<String> {
    Path::new(path)
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
}

/// An output file named by `option` must have one of `known` extensions (without the dot),
/// or none; another extension would write a format under a name that says another.
pub fn check_extension(
    option: &str,
    path: &str,
    known: &[&str],
    writes: &str,
) -> Result<(), String> {
    match extension(path) {
        Some(ext) if !known.contains(&ext.as_str()) => Err(format!(
            "{option} {path}: unknown extension '.{ext}'; {writes} {}",
            or_list(&known.iter().map(|k| format!(".{k}")).collect::<Vec<_>>())
        )),
        _ => Ok(()),
    }
}

/// `a, b or c`.
pub fn or_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// The candidate closest to `word` when it is close enough to be a typo of it (a third of
/// its length in edits, at least one); None for an exact match or nothing close.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let allowed = (word.chars().count() / 3).max(1);
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        if c == word {
            return None;
        }
        let d = crate::config::text::edit_distance(word, c);
        if d <= allowed && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::text::edit_distance;

    #[test]
    fn suggests_the_close_option_only() {
        let opts = ["--duration", "--out", "--format", "--every"];
        assert_eq!(closest("--otu", opts), Some("--out"));
        assert_eq!(closest("--durration", opts), Some("--duration"));
        assert_eq!(closest("--foo", opts), None);
        assert_eq!(closest("--out", opts), None);
        assert_eq!(edit_distance("abc", "acb"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
    }

    #[test]
    fn extension_known_or_none() {
        let known = ["csv", "npy", "mcap"];
        assert!(check_extension("--out", "run.CSV", &known, "writes").is_ok());
        assert!(check_extension("--out", "run", &known, "writes").is_ok());
        let e = check_extension("--out", "x.parquet", &known, "the batch writes").unwrap_err();
        assert_eq!(
            e,
            "--out x.parquet: unknown extension '.parquet'; the batch writes .csv, .npy or .mcap"
        );
    }
}
