//! The command line's conventions, run on the binary: help on stdout with exit 0 for every
//! command, the version, `check default`, an unknown output extension refused, an
//! unexpected argument named with the fix, unknown log levels refused. Nothing here starts
//! the node (`check` never makes a DDS participant; the runs are in tests/py, in the netns).

use std::path::PathBuf;
use std::process::{Command, Output};

use vessel_sim::io::batch::BatchArgs;
use vessel_sim::io::cli;

fn sim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vessel-sim"))
        .args(args)
        .env_remove("RUST_LOG")
        .output()
        .expect("vessel-sim runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vessel_sim_cli_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// (command line, the words its help starts with): every command and the three spellings.
const HELPS: &[(&[&str], &str)] = &[
    (&["--help"], "vessel-sim "),
    (&["-h"], "vessel-sim "),
    (&["help"], "vessel-sim "),
    (&["run", "--help"], "vessel-sim run:"),
    (&["run", "default", "-h"], "vessel-sim run:"),
    (&["help", "run"], "vessel-sim run:"),
    (&["check", "--help"], "vessel-sim check:"),
    (&["help", "check"], "vessel-sim check:"),
    (&["batch", "--help"], "vessel-sim batch:"),
    (
        &["batch", "default", "--out", "x.csv", "-h"],
        "vessel-sim batch:",
    ),
    (&["help", "batch"], "vessel-sim batch:"),
    (&["sweep", "--help"], "vessel-sim sweep:"),
    (&["help", "sweep"], "vessel-sim sweep:"),
    (&["sweep", "merge", "--help"], "vessel-sim sweep merge:"),
    (&["help", "sweep", "merge"], "vessel-sim sweep merge:"),
    (&["vessel", "--help"], "vessel-sim vessel:"),
    (
        &["vessel", "clarke83", "--help"],
        "vessel-sim vessel clarke83:",
    ),
    (
        &["help", "vessel", "clarke83"],
        "vessel-sim vessel clarke83:",
    ),
];

#[test]
fn help_of_every_command_is_on_stdout_with_exit_0() {
    for (args, head) in HELPS {
        let o = sim(args);
        let out = text(&o.stdout);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
        assert!(o.stderr.is_empty(), "{args:?}: stderr {}", text(&o.stderr));
        assert!(out.starts_with(head), "{args:?}: {out}");
        assert!(out.contains("Exit codes:"), "{args:?}: {out}");
        assert!(out.contains("-h, --help"), "{args:?}: {out}");
    }
    // The overview names every command.
    let top = text(&sim(&["--help"]).stdout);
    for c in [
        "run",
        "check",
        "batch",
        "sweep",
        "sweep merge",
        "vessel clarke83",
        "help",
    ] {
        assert!(top.contains(&format!("\n  {c} ")), "{c}: {top}");
    }
    // No such command: an error, not help.
    let o = sim(&["help", "bacth"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    assert!(text(&o.stderr).contains("did you mean 'batch'?"));
}

#[test]
fn every_option_the_help_names_is_taken() {
    // batch: each option of its help, with a value, parses (not an unexpected argument).
    let help = vessel_sim::io::batch::help();
    let options = cli::options_in(&help);
    assert!(options.len() >= 5, "{options:?}");
    for opt in options.iter().filter(|o| **o != "--help") {
        let value = match *opt {
            "--format" => "csv",
            "--out" => "x.csv",
            _ => "2",
        };
        let args: Vec<String> = ["default", opt, value].map(String::from).to_vec();
        assert!(
            BatchArgs::parse(&args).is_ok(),
            "batch {opt}: {:?}",
            BatchArgs::parse(&args)
        );
    }
    // check: each of its options (run's, checked alike) on the binary.
    let dir = scratch("options");
    for opt in cli::options_in(&cli::check_help()) {
        let value = match opt {
            "--csv" => dir.join("t.csv").display().to_string(),
            "--record" => dir.join("t.mcap").display().to_string(),
            "--duration" => "3".into(),
            _ => continue, // --help, and the ROS arguments after --ros-args
        };
        let o = sim(&["check", "default", opt, &value]);
        assert_eq!(o.status.code(), Some(0), "check {opt}: {}", text(&o.stderr));
    }
    // `check` writes nothing.
    assert!(!dir.join("t.csv").exists() && !dir.join("t.mcap").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn version_names_the_crate_and_the_ros_distribution_built_for() {
    let distro = if cfg!(feature = "humble") {
        "humble"
    } else {
        "jazzy"
    };
    let expected = format!(
        "vessel-sim {} (ROS 2 {distro})\n",
        env!("CARGO_PKG_VERSION")
    );
    for flag in ["--version", "-V"] {
        let o = sim(&[flag]);
        assert_eq!(o.status.code(), Some(0));
        assert_eq!(text(&o.stdout), expected);
        assert!(o.stderr.is_empty());
    }
}

#[test]
fn check_default_is_the_default_scenario_file() {
    let o = sim(&["check", "default"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("config/scenarios/default.yaml");
    let f = sim(&["check", file.to_str().unwrap()]);
    assert_eq!(f.status.code(), Some(0), "{}", text(&f.stderr));
    // The same summary but for the first line, which names where the scenario came from.
    let tail = |o: &Output| text(&o.stdout).split_once('\n').unwrap().1.to_string();
    assert_eq!(tail(&o), tail(&f));
    assert!(text(&o.stdout).ends_with("\nok\n"));
    // run --duration is the summary's length.
    let d = sim(&["check", "default", "--duration", "7.5"]);
    assert!(text(&d.stdout).contains("for 7.5 s"), "{}", text(&d.stdout));
    for bad in ["0", "-1", "inf", "NaN", "soon"] {
        let e = sim(&["check", "default", "--duration", bad]);
        assert_eq!(e.status.code(), Some(2), "--duration {bad}");
        assert!(
            text(&e.stderr).contains("--duration"),
            "{}",
            text(&e.stderr)
        );
    }
}

#[test]
fn an_unknown_output_extension_is_refused_with_the_known_ones() {
    let dir = scratch("ext");
    let out = dir.join("x.parquet");
    let o = sim(&[
        "batch",
        "default",
        "--duration",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains(out.to_str().unwrap()), "{e}");
    assert!(e.contains(".csv, .npy or .mcap"), "{e}");
    assert!(!out.exists(), "nothing written under the wrong name");
    // --format names the format whatever the extension; a known extension in any case.
    for (args, file) in [
        (vec!["--format", "csv"], "y.dat"),
        (vec![], "z.CSV"),
        (vec![], "plain"),
    ] {
        let path = dir.join(file);
        let mut a = vec!["batch", "default", "--duration", "0.05", "--out"];
        a.push(path.to_str().unwrap());
        a.extend(args);
        let o = sim(&a);
        assert_eq!(o.status.code(), Some(0), "{a:?}: {}", text(&o.stderr));
        assert!(std::fs::read_to_string(&path)
            .unwrap()
            .starts_with("t,N,E,D,"));
    }
    // run's and check's --csv and --record each take their own.
    for (opt, file, known) in [("--csv", "t.npy", ".csv"), ("--record", "t.csv", ".mcap")] {
        let path = dir.join(file);
        let o = sim(&["check", "default", opt, path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{opt} {file}");
        let e = text(&o.stderr);
        assert!(
            e.contains(path.to_str().unwrap()) && e.contains(known),
            "{e}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_unexpected_argument_is_named_with_the_fix() {
    let o = sim(&["batch", "default", "--otu", "x.csv"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        text(&o.stderr),
        "vessel-sim batch: unexpected argument '--otu' for 'batch'\n  did you mean '--out'?\n  see 'vessel-sim batch --help'\n"
    );
    // Nothing close: no suggestion; never the whole usage.
    for (args, command) in [
        (&["batch", "default", "--foo"][..], "batch"),
        (&["check", "default", "--foo"][..], "check"),
        (&["run", "--foo"][..], "run"),
        (&["sweep", "s.yaml", "--foo"][..], "sweep"),
        (&["sweep", "merge", "--foo"][..], "sweep merge"),
        (&["vessel", "clarke83", "--foo", "1"][..], "vessel clarke83"),
    ] {
        let o = sim(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = text(&o.stderr);
        assert!(
            e.contains(&format!("unexpected argument '--foo' for '{command}'")),
            "{e}"
        );
        assert!(
            e.contains(&format!("see 'vessel-sim {command} --help'")),
            "{e}"
        );
        assert!(!e.contains("did you mean") && !e.contains("usage:"), "{e}");
    }
    for (args, meant) in [
        (&["check", "default", "--durration", "3"][..], "--duration"),
        (&["sweep", "s.yaml", "--jbos", "2"][..], "--jobs"),
        (&["vessel", "clarke83", "--lenght-m", "9"][..], "--length-m"),
    ] {
        let e = text(&sim(args).stderr);
        assert!(
            e.contains(&format!("did you mean '{meant}'?")),
            "{args:?}: {e}"
        );
    }
    // A second scenario, a mistyped command, a missing value: each named.
    let e = text(&sim(&["check", "default", "other.yaml"]).stderr);
    assert!(
        e.contains("unexpected argument 'other.yaml' for 'check'"),
        "{e}"
    );
    let o = sim(&["bacth", "default"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("unknown command 'bacth'"));
    assert!(text(&o.stderr).contains("did you mean 'batch'?"));
    for (args, option) in [
        (&["batch", "default", "--out"][..], "--out"),
        (&["batch", "default", "--out", "--every", "2"][..], "--out"),
        (&["check", "default", "--duration"][..], "--duration"),
        (&["sweep", "s.yaml", "--jobs"][..], "--jobs"),
        (&["vessel", "clarke83", "--beam-m"][..], "--beam-m"),
    ] {
        let o = sim(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = text(&o.stderr);
        assert!(e.contains(&format!("{option} needs a value")), "{e}");
    }
}

#[test]
fn unknown_log_levels_are_refused_and_rcl_levels_taken() {
    for level in [
        "debug",
        "INFO",
        "Warn",
        "error",
        "FATAL",
        "unset",
        "rustdds:=debug",
    ] {
        let o = sim(&["check", "default", "--ros-args", "--log-level", level]);
        assert_eq!(o.status.code(), Some(0), "{level}: {}", text(&o.stderr));
    }
    for level in ["verbose", "warning", "rustdds:=loud", ":=info"] {
        let o = sim(&["check", "default", "--ros-args", "--log-level", level]);
        assert_eq!(o.status.code(), Some(2), "{level}");
        let e = text(&o.stderr);
        assert!(e.contains(&format!("'{level}'")), "{e}");
    }
    let e = text(&sim(&["check", "default", "--ros-args", "--log-level", "verbose"]).stderr);
    assert!(e.contains("debug, info, warn, error or fatal"), "{e}");
}
