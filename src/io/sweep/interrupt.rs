//! SIGINT and SIGTERM during a sweep: the first one sets a flag (no new run starts, the
//! running ones are stopped, what is done stays written); a second one ends the process at
//! once, with the shell's status for the signal (128 + its number).

use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::Mutex;

/// The signal received, 0 for none.
static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// The signal that asked the sweep to stop (`libc::SIGINT`, `libc::SIGTERM`), if any.
pub fn requested() -> Option<i32> {
    match SIGNAL.load(Ordering::Relaxed) {
        0 => None,
        s => Some(s),
    }
}

/// The signal's name, for messages.
pub fn name(signal: i32) -> &'static str {
    match signal {
        2 => "SIGINT",
        15 => "SIGTERM",
        _ => "a signal",
    }
}

/// The exit status a shell gives a process ended by `signal`.
pub fn exit_code(signal: i32) -> i32 {
    128 + signal
}

#[cfg(feature = "ros")]
mod imp {
    use super::*;

    extern "C" fn on_signal(signal: libc::c_int) {
        // Only async-signal-safe calls here: an atomic swap and _exit.
        if SIGNAL.swap(signal, Ordering::Relaxed) != 0 {
            // SAFETY: _exit is async-signal-safe.
            unsafe { libc::_exit(128 + signal) };
        }
    }

    /// The handlers in place while at least one sweep of this process runs (sweeps run
    /// in-process by tests may overlap): how many, and the handlers found before the first.
    static INSTALLED: Mutex<(usize, Vec<(libc::c_int, libc::sigaction)>)> =
        Mutex::new((0, Vec::new()));

    pub fn install() {
        let mut g = INSTALLED.lock().unwrap_or_else(|e| e.into_inner());
        if g.0 == 0 {
            SIGNAL.store(0, Ordering::Relaxed);
            g.1.clear();
            for signal in [libc::SIGINT, libc::SIGTERM] {
                // SAFETY: a zeroed sigaction is valid (no flags, empty mask) before it is
                // filled in; sigaction only reads `new` and writes `old`.
                unsafe {
                    let mut new: libc::sigaction = std::mem::zeroed();
                    new.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as usize;
                    libc::sigemptyset(&mut new.sa_mask);
                    new.sa_flags = libc::SA_RESTART;
                    let mut old: libc::sigaction = std::mem::zeroed();
                    if libc::sigaction(signal, &new, &mut old) == 0 {
                        g.1.push((signal, old));
                    }
                }
            }
        }
        g.0 += 1;
    }

    pub fn uninstall() {
        let mut g = INSTALLED.lock().unwrap_or_else(|e| e.into_inner());
        g.0 = g.0.saturating_sub(1);
        if g.0 == 0 {
            for (signal, old) in g.1.drain(..) {
                // SAFETY: putting back the handler sigaction gave us.
                unsafe { libc::sigaction(signal, &old, std::ptr::null_mut()) };
            }
        }
    }
}

#[cfg(not(feature = "ros"))]
mod imp {
    // Without the `ros` feature (and so without libc) a sweep is not told of signals: the
    // default action ends it, and --resume goes on from its progress file all the same.
    pub fn install() {}
    pub fn uninstall() {}
}

/// The handlers, installed while it lives.
pub struct Guard(());

impl Guard {
    pub fn install() -> Guard {
        imp::install();
        Guard(())
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        imp::uninstall();
    }
}
