"""tools/record.py's command line with a readiness signal for tests: once every topic named
in $RECORD_READY_TOPICS (comma-separated) has been recorded at least once, the file
$RECORD_READY_FILE is created. A sample recorded proves what discovery alone cannot: that
the publisher's writer has matched this recorder's reader (volatile samples written before
that match are never delivered)."""

import os
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tools"))
import record  # noqa: E402

_TOPICS = [t for t in os.environ["RECORD_READY_TOPICS"].split(",") if t]
_READY = pathlib.Path(os.environ["RECORD_READY_FILE"])
_poll = record.Recorder.poll


def _poll_and_signal(self):
    n = _poll(self)
    if n and not _READY.exists() and all(t in self.recorded and self.recorded[t].count > 0 for t in _TOPICS):
        _READY.touch()
    return n


record.Recorder.poll = _poll_and_signal

if __name__ == "__main__":
    sys.exit(record.main())
