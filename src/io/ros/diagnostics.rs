//! Loop statistics: tick jitter, overruns, real-time factor, command health; reported
//! on /diagnostics at 1 Hz (wall clock) and as a JSON summary on stderr at exit.

use super::messages::{DiagnosticArray, DiagnosticStatus, Header, KeyValue, Time};

/// Percentiles of a sample set, in the samples' unit; `None` if empty.
pub fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let i = ((p / 100.0) * (sorted.len() - 1) as f64).round() as usize;
    Some(sorted[i.min(sorted.len() - 1)])
}

/// Jitter samples (us) of a window and of the whole run (capped).
#[derive(Default, Debug)]
pub struct Jitter {
    pub window: Vec<f64>,
    pub run: Vec<f64>,
}

impl Jitter {
    const RUN_CAP: usize = 2_000_000;
    pub fn push(&mut self, us: f64) {
        self.window.push(us);
        if self.run.len() < Self::RUN_CAP {
            self.run.push(us);
        }
    }
    pub fn stats(v: &[f64]) -> (f64, f64, f64) {
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        (
            percentile(&s, 50.0).unwrap_or(0.0),
            percentile(&s, 99.0).unwrap_or(0.0),
            s.last().copied().unwrap_or(0.0),
        )
    }
}

/// One /diagnostics report.
pub struct Report<'a> {
    pub node: &'a str,
    pub stamp: Time,
    pub fault: Option<&'a str>,
    pub values: Vec<(&'static str, String)>,
    pub warn: Option<String>,
}

impl Report<'_> {
    pub fn to_msg(&self) -> DiagnosticArray {
        array(self.stamp, vec![self.status("simulation loop")])
    }

    /// This report as the status `<node>: <what>`: ERROR with a fault, WARN with a
    /// warning, else OK "running".
    pub fn status(&self, what: &str) -> DiagnosticStatus {
        let (level, message) = match (self.fault, &self.warn) {
            (Some(f), _) => (2u8, f.to_string()),
            (None, Some(w)) => (1u8, w.clone()),
            (None, None) => (0u8, "running".to_string()),
        };
        DiagnosticStatus {
            level,
            name: format!("{}: {what}", self.node.trim_start_matches('/')),
            message,
            hardware_id: "vessel-sim".into(),
            values: self
                .values
                .iter()
                .map(|(k, v)| KeyValue {
                    key: k.to_string(),
                    value: v.clone(),
                })
                .collect(),
        }
    }
}

/// One /diagnostics message of several statuses.
pub fn array(stamp: Time, status: Vec<DiagnosticStatus>) -> DiagnosticArray {
    DiagnosticArray {
        header: Header {
            stamp,
            frame_id: String::new(),
        },
        status,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_of_a_known_set() {
        let v: Vec<f64> = (0..=100).map(f64::from).collect();
        assert_eq!(percentile(&v, 50.0), Some(50.0));
        assert_eq!(percentile(&v, 99.0), Some(99.0));
        assert_eq!(Jitter::stats(&[3.0, 1.0, 2.0]), (2.0, 3.0, 3.0));
    }
}
