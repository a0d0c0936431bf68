//! The node's log on /rosout, as every ROS 2 node's (`ros2 topic echo /rosout`, rqt_console):
//! the records of this crate that the stderr logger prints go to /rosout too, stamped with the
//! wall clock as rcl stamps them. A thread of its own publishes them, so that a record logged
//! by the tick thread never waits for DDS; when its queue is full a record reaches stderr only.

use std::sync::mpsc::{sync_channel, SyncSender};
use std::sync::OnceLock;

use ros2_client::builtin_interfaces::Time;
use ros2_client::log::LogLevel;
use ros2_client::rosout::{NodeLoggingHandle, RosoutRaw};

/// Records waiting for the publishing thread.
const QUEUE: usize = 256;

struct Entry {
    level: LogLevel,
    msg: String,
    file: String,
    line: u32,
}

static SINK: OnceLock<SyncSender<Entry>> = OnceLock::new();

/// Start forwarding to the node's /rosout writer (once per process; later calls are ignored).
pub fn attach(handle: NodeLoggingHandle) {
    let (tx, rx) = sync_channel::<Entry>(QUEUE);
    if SINK.set(tx).is_err() {
        return;
    }
    let _ = std::thread::Builder::new()
        .name("rosout".into())
        .spawn(move || {
            for e in rx {
                let name = handle.base_name().to_string();
                handle.rosout_raw(Time::now(), e.level, &name, &e.msg, &e.file, "", e.line);
            }
        });
}

/// Queue `record` for /rosout if it is this crate's (DDS's own records could loop back here).
pub fn forward(record: &log::Record) {
    if !record.target().starts_with("vessel_sim") {
        return;
    }
    let Some(tx) = SINK.get() else { return };
    let level = match record.level() {
        log::Level::Error => LogLevel::Error,
        log::Level::Warn => LogLevel::Warn,
        log::Level::Info => LogLevel::Info,
        log::Level::Debug | log::Level::Trace => LogLevel::Debug,
    };
    let _ = tx.try_send(Entry {
        level,
        msg: record.args().to_string(),
        file: record.file().unwrap_or("").to_string(),
        line: record.line().unwrap_or(0),
    });
}
