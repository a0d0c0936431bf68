//! A sweep's progress in its output folder, so that a crash or a signal loses no finished
//! run and `--resume DIR` goes on where it stopped.
//!
//! `progress.csv` (`progress-I-of-N.csv` for `--shard I/N`) is a line naming the sweep, the
//! summary's header, then each run's summary row as the run finishes (in the order they
//! finish, each appended and handed to the system at once). The summary (`summary.csv`,
//! sorted by run id) is written from it when every selected run is done.
//!
//! ```text
//! # vessel-sim sweep progress: sweep=5f0c1e2d3a4b6978 seed=1 runs=240 shard=2/3 ids=80:0d1e2f3a4b5c6d7e
//! run,runs,environment.waves.hs_m,...,status,max_distance_m,...,detail
//! 4,240,0.5,...
//! ```
//! `sweep` is a hash (FNV-1a, 64 bits) of the sweep file's parsed content and its base
//! scenario's (comments and layout do not count); `ids` the count and a hash of the selected
//! run ids (`--shard`, `--run`). A resume checks each against the sweep it is given.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use serde_yaml::Value;

use super::spec::Sweep;

/// FNV-1a, 64 bits: a stable hash (the standard library's may change between releases).
fn fnv1a(bytes: &[u8], mut h: u64) -> u64 {
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// What a progress file must match to be resumed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Identity {
    pub sweep: String,
    pub seed: u64,
    pub runs: usize,
    /// `I/N` or `all`.
    pub shard: String,
    /// `COUNT:HASH` of the selected ids.
    pub ids: String,
}

impl Identity {
    pub fn of(sweep: &Sweep, shard: Option<(usize, usize)>, ids: &[usize]) -> Identity {
        // The parsed content, written back by serde_yaml: one text for one content.
        let doc: Value = serde_yaml::from_str(&sweep.text).unwrap_or(Value::Null);
        let text = serde_yaml::to_string(&doc).unwrap_or_default();
        let scenario = serde_yaml::to_string(&sweep.scenario.value).unwrap_or_default();
        let mut h = fnv1a(text.as_bytes(), FNV_OFFSET);
        h = fnv1a(&[0], h);
        h = fnv1a(scenario.as_bytes(), h);
        let mut ih = FNV_OFFSET;
        for id in ids {
            ih = fnv1a(&(*id as u64).to_le_bytes(), ih);
        }
        Identity {
            sweep: format!("{h:016x}"),
            seed: sweep.seed,
            runs: sweep.run_count(),
            shard: shard
                .map(|(i, n)| format!("{i}/{n}"))
                .unwrap_or_else(|| "all".into()),
            ids: format!("{}:{ih:016x}", ids.len()),
        }
    }

    pub fn line(&self) -> String {
        format!(
            "# vessel-sim sweep progress: sweep={} seed={} runs={} shard={} ids={}",
            self.sweep, self.seed, self.runs, self.shard, self.ids
        )
    }

    fn parse(line: &str) -> Option<Identity> {
        let rest = line.strip_prefix("# vessel-sim sweep progress: ")?;
        let mut fields = BTreeMap::new();
        for kv in rest.split_whitespace() {
            let (k, v) = kv.split_once('=')?;
            fields.insert(k, v);
        }
        Some(Identity {
            sweep: fields.get("sweep")?.to_string(),
            seed: fields.get("seed")?.parse().ok()?,
            runs: fields.get("runs")?.parse().ok()?,
            shard: fields.get("shard")?.to_string(),
            ids: fields.get("ids")?.to_string(),
        })
    }

    /// Why a progress file of `there` is not this sweep's, or None.
    fn mismatch(&self, there: &Identity) -> Option<String> {
        if there.seed != self.seed {
            return Some(format!(
                "its sweep seed is {}, this sweep's is {}",
                there.seed, self.seed
            ));
        }
        if there.runs != self.runs {
            return Some(format!(
                "it is a sweep of {} runs, this one has {}",
                there.runs, self.runs
            ));
        }
        if there.shard != self.shard {
            return Some(format!(
                "it ran the runs of shard {}, this is shard {}",
                there.shard, self.shard
            ));
        }
        if there.sweep != self.sweep {
            return Some(format!(
                "the sweep file or its scenario differs from the one it ran (content hash {} there, {} here)",
                there.sweep, self.sweep
            ));
        }
        if there.ids != self.ids {
            let count = |s: &str| s.split(':').next().unwrap_or("?").to_string();
            return Some(format!(
                "it ran another selection of runs (--run, --shard): {} runs there, {} here",
                count(&there.ids),
                count(&self.ids)
            ));
        }
        None
    }
}

/// The progress file of a shard (or of the whole sweep).
pub fn progress_path(dir: &Path, shard: Option<(usize, usize)>) -> PathBuf {
    dir.join(match shard {
        Some((i, n)) => format!("progress-{i}-of-{n}.csv"),
        None => "progress.csv".into(),
    })
}

/// The summary of a shard (or of the whole sweep).
pub fn summary_path(dir: &Path, shard: Option<(usize, usize)>) -> PathBuf {
    dir.join(match shard {
        Some((i, n)) => format!("summary-{i}-of-{n}.csv"),
        None => "summary.csv".into(),
    })
}

/// The rows of a progress file, by run id, each as written (no line break).
pub type Done = BTreeMap<usize, String>;

/// The progress file, open for appending rows.
pub struct Progress {
    file: File,
    pub path: PathBuf,
}

impl Progress {
    /// A new progress file (any earlier one replaced): the identity and the header.
    pub fn create(path: &Path, identity: &Identity, header: &str) -> Result<Progress, String> {
        let mut file =
            File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        file.write_all(format!("{}\n{header}\n", identity.line()).as_bytes())
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        Ok(Progress {
            file,
            path: path.to_path_buf(),
        })
    }

    /// The progress file of an earlier start of this sweep, its rows, open for more; Err
    /// when it is another sweep's. A last line without its line break (the process ended
    /// while writing it) is dropped from the file.
    pub fn resume(
        path: &Path,
        identity: &Identity,
        header: &str,
        ids: &[usize],
    ) -> Result<(Progress, Done), String> {
        let name = path.display();
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {name}: {e}"))?;
        let complete = text.rfind('\n').map(|i| i + 1).unwrap_or(0);
        let mut lines = text[..complete].lines();
        let there = lines.next().and_then(Identity::parse).ok_or_else(|| {
            format!("{name}: not a sweep's progress file (its first line names none)")
        })?;
        if let Some(why) = identity.mismatch(&there) {
            return Err(format!(
                "--resume: {name} is not of this sweep: {why}; resume it with the sweep file \
                 and options it was started with, or give another --out folder to start this one"
            ));
        }
        if lines.next() != Some(header) {
            return Err(format!(
                "--resume: {name}: its columns differ from this sweep's summary header"
            ));
        }
        let selected: std::collections::BTreeSet<usize> = ids.iter().copied().collect();
        let width = super::csv_split(header).len();
        let mut done = Done::new();
        for (k, line) in lines.enumerate() {
            let at = k + 3;
            let cells = super::csv_split(line);
            let id = cells.first().and_then(|c| c.parse::<usize>().ok());
            let runs = cells.get(1).and_then(|c| c.parse::<usize>().ok());
            match (id, runs) {
                (Some(id), Some(runs))
                    if runs == identity.runs && selected.contains(&id) && cells.len() == width =>
                {
                    done.entry(id).or_insert_with(|| line.to_string());
                }
                _ => {
                    return Err(format!(
                        "--resume: {name}:{at}: not a row of this sweep's runs: `{line}`"
                    ))
                }
            }
        }
        let file = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| format!("cannot open {name}: {e}"))?;
        if complete < text.len() {
            file.set_len(complete as u64)
                .map_err(|e| format!("cannot truncate {name}: {e}"))?;
        }
        let mut file = file;
        use std::io::Seek;
        file.seek(std::io::SeekFrom::End(0))
            .map_err(|e| format!("{name}: {e}"))?;
        Ok((
            Progress {
                file,
                path: path.to_path_buf(),
            },
            done,
        ))
    }

    /// One run's row, appended in one write.
    pub fn append(&mut self, row: &str) -> std::io::Result<()> {
        let mut line = String::with_capacity(row.len() + 1);
        line.push_str(row);
        line.push('\n');
        self.file.write_all(line.as_bytes())
    }
}

/// The summary: the header and the rows by run id, written beside and renamed into place,
/// so that a summary file is always whole.
pub fn write_summary(path: &Path, header: &str, done: &Done) -> Result<u64, String> {
    let mut text =
        String::with_capacity(header.len() + 1 + done.values().map(|r| r.len() + 1).sum::<usize>());
    text.push_str(header);
    text.push('\n');
    for row in done.values() {
        text.push_str(row);
        text.push('\n');
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, &text).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(text.len() as u64)
}
