//! What a lockstep tick waits for, said while it waits: the craft, the topics whose
//! stamped command would answer it, and what discovery shows of the controller (who
//! publishes on those topics or on topics of the same name in another namespace, who
//! subscribes to /clock and the state), with the likely fix. The loop logs it and puts it
//! on /diagnostics once a tick has waited `REPORT_AFTER` of wall time, then every
//! `REPORT_EVERY` while it still waits.

use std::time::Duration;

use super::topics::Names;

/// A tick waiting this long (wall time) is reported.
pub const REPORT_AFTER: Duration = Duration::from_secs(1);
/// While it still waits, the report is repeated this often.
pub const REPORT_EVERY: Duration = Duration::from_secs(10);

/// One lockstep craft's topics as the node resolved them.
#[derive(Clone, Debug, Default)]
pub struct CraftTopics {
    /// The craft's namespace (`/otter`, or `/` for the root).
    pub namespace: String,
    /// (relative name, resolved name) of the commands that answer a tick: they carry a
    /// stamp.
    pub stamped: Vec<(String, String)>,
    /// (relative name, resolved name) of the commands without a stamp.
    pub unstamped: Vec<(String, String)>,
    /// The state a controller reads (resolved `odom`).
    pub state: (String, String),
}

impl CraftTopics {
    /// The topics of a craft under `names` with `thrusters` and `fins` (names; whether
    /// each thruster is an azimuth one).
    pub fn new(names: &Names, thrusters: &[(String, bool)], fins: &[String]) -> Self {
        let pair = |rel: String| {
            let full = names.resolve(&rel);
            (rel, full)
        };
        let mut stamped = vec![
            pair("cmd_wrench_stamped".into()),
            pair("thrusters/cmd".into()),
        ];
        if !fins.is_empty() {
            stamped.push(pair("fins/cmd".into()));
        }
        let mut unstamped = vec![pair("cmd_wrench".into())];
        for (t, azimuth) in thrusters {
            unstamped.push(pair(format!("thrusters/{t}/cmd")));
            if *azimuth {
                unstamped.push(pair(format!("thrusters/{t}/angle")));
            }
        }
        for f in fins {
            unstamped.push(pair(format!("fins/{f}/cmd")));
        }
        Self {
            namespace: names.namespace.clone(),
            stamped,
            unstamped,
            state: pair("odom".into()),
        }
    }
}

/// What discovery shows: the ROS topic names of the other participants' writers and
/// readers (one entry per endpoint).
#[derive(Clone, Debug, Default)]
pub struct Graph {
    pub writers: Vec<String>,
    pub readers: Vec<String>,
}

impl Graph {
    /// From DDS topic names: ROS topics are `rt/<name>`; the rest (services, discovery)
    /// is left out.
    pub fn from_dds<'a>(
        writers: impl Iterator<Item = &'a str>,
        readers: impl Iterator<Item = &'a str>,
    ) -> Self {
        let ros = |t: &str| t.strip_prefix("rt/").map(|n| format!("/{n}"));
        Self {
            writers: writers.filter_map(ros).collect(),
            readers: readers.filter_map(ros).collect(),
        }
    }

    fn count(list: &[String], topic: &str) -> usize {
        list.iter().filter(|t| *t == topic).count()
    }

    /// Topics of `list` named `rel` in another namespace than `full`'s (deduplicated).
    fn elsewhere(list: &[String], rel: &str, full: &str) -> Vec<String> {
        let tail = format!("/{rel}");
        let mut v: Vec<String> = list
            .iter()
            .filter(|t| t.ends_with(&tail) && *t != full)
            .cloned()
            .collect();
        v.sort();
        v.dedup();
        v
    }
}

/// The namespace of `topic`, named `rel` in it: `/cmd_wrench_stamped` is in `/`.
fn namespace_of(topic: &str, rel: &str) -> String {
    let ns = &topic[..topic.len() - rel.len() - 1];
    if ns.is_empty() {
        "/".into()
    } else {
        ns.to_string()
    }
}

/// The report for craft `who` (`""`: the only one) waiting at the tick stamped
/// `stamp_s` for `waited_s` (wall), from discovery `g`, on DDS domain `domain_id`.
pub fn describe(
    who: &str,
    c: &CraftTopics,
    g: &Graph,
    stamp_s: f64,
    waited_s: f64,
    domain_id: u16,
) -> String {
    let names = |v: &[(String, String)]| {
        v.iter()
            .map(|(_, f)| f.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = format!(
        "lockstep: {who}tick at t = {stamp_s:.3} s has waited {waited_s:.1} s (wall) for a command stamped >= {stamp_s:.3} s on {} (an array's stamp: `stamp=<sec>.<nanosec>` in its layout.dim[0].label)",
        names(&c.stamped)
    );
    let mut fixes: Vec<String> = Vec::new();
    let mut heard = false;

    // Who publishes commands.
    let publishing: Vec<String> = c
        .stamped
        .iter()
        .filter_map(|(_, f)| match Graph::count(&g.writers, f) {
            0 => None,
            n => Some(format!("{f} ({n})")),
        })
        .collect();
    let unstamped: Vec<String> = c
        .unstamped
        .iter()
        .filter(|(_, f)| Graph::count(&g.writers, f) > 0)
        .map(|(_, f)| f.clone())
        .collect();
    let mut other_ns: Vec<(String, String)> = Vec::new();
    let commands = c
        .stamped
        .iter()
        .chain(&c.unstamped)
        .map(|t| (t, &g.writers));
    for ((rel, full), list) in commands.chain([(&c.state, &g.readers)]) {
        for t in Graph::elsewhere(list, rel, full) {
            let ns = namespace_of(&t, rel);
            other_ns.push((t, ns));
        }
    }
    if !publishing.is_empty() {
        heard = true;
        out += &format!(
            "; discovery: publishers on {}, but no command stamped >= {stamp_s:.3} s came",
            publishing.join(", ")
        );
        fixes.push(
            "stamp each command with the stamp of the state it answers (the /clock time: use_sim_time)".into(),
        );
    } else {
        out += "; discovery: nothing publishes on them";
        if !unstamped.is_empty() {
            heard = true;
            out += &format!(", only on {} (unstamped)", unstamped.join(", "));
            fixes.push("publish cmd_wrench_stamped, or thrusters/cmd with its stamp label: an unstamped command answers no tick".into());
        }
    }
    if !other_ns.is_empty() {
        heard = true;
        let list: Vec<String> = other_ns
            .iter()
            .map(|(t, ns)| format!("{t} (namespace {ns})"))
            .collect();
        out += &format!("; the same names in another namespace: {}", list.join(", "));
        fixes.push(format!(
            "run the controller in {}: `--ros-args -r __ns:={}` (or remap its topics)",
            c.namespace, c.namespace
        ));
    }

    // Who reads the clock and the state.
    let state = &c.state.1;
    let subscribed: Vec<String> = ["/clock", state.as_str()]
        .iter()
        .filter_map(|t| match Graph::count(&g.readers, t) {
            0 => None,
            n => Some(format!("{t} ({n})")),
        })
        .collect();
    if subscribed.is_empty() {
        out += &format!("; nothing subscribes to /clock or {state}");
    } else {
        heard = true;
        out += &format!("; subscribers on {}", subscribed.join(", "));
    }
    if !heard {
        fixes.push(format!(
            "is the controller running, on the same ROS_DOMAIN_ID ({domain_id}) and discovery range (ROS_AUTOMATIC_DISCOVERY_RANGE) as this node?"
        ));
    }
    if !fixes.is_empty() {
        out += &format!(". Likely fix: {}", fixes.join("; "));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn otter() -> CraftTopics {
        CraftTopics::new(
            &Names::new("/otter", "vessel_sim", &[]),
            &[("port".into(), false), ("starboard".into(), false)],
            &[],
        )
    }

    #[test]
    fn a_controller_in_the_root_namespace_gets_the_remap() {
        let g = Graph::from_dds(
            ["rt/cmd_wrench_stamped", "rq/x/get_parametersRequest"].into_iter(),
            ["rt/odom", "rt/clock"].into_iter(),
        );
        let s = describe("", &otter(), &g, 0.0, 1.0, 7);
        assert!(
            s.contains("on /otter/cmd_wrench_stamped, /otter/thrusters/cmd"),
            "{s}"
        );
        assert!(s.contains("nothing publishes on them"), "{s}");
        assert!(
            s.contains("/cmd_wrench_stamped (namespace /), /odom (namespace /)"),
            "{s}"
        );
        assert!(s.contains("`--ros-args -r __ns:=/otter`"), "{s}");
        assert!(s.contains("subscribers on /clock (1)"), "{s}");
        assert!(!s.contains("ROS_DOMAIN_ID"), "{s}");
    }

    #[test]
    fn nobody_at_all_asks_for_the_controller_and_the_domain() {
        let s = describe("alpha: ", &otter(), &Graph::default(), 0.5, 12.0, 7);
        assert!(
            s.starts_with("lockstep: alpha: tick at t = 0.500 s has waited 12.0 s"),
            "{s}"
        );
        assert!(
            s.contains("nothing subscribes to /clock or /otter/odom"),
            "{s}"
        );
        assert!(
            s.contains("is the controller running, on the same ROS_DOMAIN_ID (7)"),
            "{s}"
        );
    }

    #[test]
    fn a_publisher_without_a_stamp_is_named() {
        let g = Graph {
            writers: vec!["/otter/thrusters/port/cmd".into()],
            readers: vec!["/otter/odom".into()],
        };
        let s = describe("", &otter(), &g, 0.0, 1.0, 0);
        assert!(
            s.contains("only on /otter/thrusters/port/cmd (unstamped)"),
            "{s}"
        );
        assert!(s.contains("an unstamped command answers no tick"), "{s}");
        let g = Graph {
            writers: vec!["/otter/cmd_wrench_stamped".into()],
            readers: vec!["/otter/odom".into()],
        };
        let s = describe("", &otter(), &g, 0.0, 1.0, 0);
        assert!(
            s.contains("publishers on /otter/cmd_wrench_stamped (1), but no command stamped"),
            "{s}"
        );
        assert!(!s.contains("__ns"), "{s}");
    }
}
