#!/usr/bin/env bash
# Build the fuzz targets (cargo-fuzz, libFuzzer, no sanitizer: the toolchain is stable) and
# run each in turn for at most SECONDS (and at most RUNS executions), one at a time.
#   bash fuzz/run.sh 10                  # smoke: 10 s per target (tests/run_all.sh)
#   nice -n 19 bash fuzz/run.sh 1800 10000000 [TARGET...]   # the long runs
#   bash fuzz/run.sh --build-only        # build every target, run none
#   FUZZ_CODEGEN_UNITS=16 bash fuzz/run.sh 12   # a quicker build, slower fuzzing (the smoke run)
#   FUZZ_TIMEOUT_S=5 bash fuzz/run.sh 60   # one input taking longer is a failure (default 10 s)
# Prints one line per target: executions, seconds, crashes; exits non-zero on a crash (the
# input is kept in fuzz/artifacts/TARGET/). New corpus entries go to target/fuzz-corpus/.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"
seconds="${1:?usage: fuzz/run.sh SECONDS [RUNS] [TARGET...]}"
runs="${2:--1}"
# Per input: the slowest seed (a fleet of three in a spread sea, built and stepped) takes
# well under a second; an input running 10 s is a hang, reported like a crash.
timeout_s="${FUZZ_TIMEOUT_S:-10}"
shift $(( $# >= 2 ? 2 : 1 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(command_cdr wamit_reader mss_json_reader vessel_yaml scenario_yaml)

# cargo-fuzz, pinned; about a minute to build from crates.io on 2 cores.
if ! cargo fuzz --version >/dev/null 2>&1; then
  cargo install cargo-fuzz --version 0.13.1 --locked
fi
# Stable Rust: -s none (no -Zsanitizer); coverage instrumentation (sancov) works on stable.
# cargo-fuzz compiles every crate as one codegen unit (the fastest fuzzing, and the slowest
# build on 2 cores); FUZZ_CODEGEN_UNITS=16 builds quicker, for smoke runs.
cgu=()
[ -z "${FUZZ_CODEGEN_UNITS:-}" ] || cgu=(--codegen-units "$FUZZ_CODEGEN_UNITS")
for t in "${targets[@]}"; do cargo fuzz build -s none "${cgu[@]}" --target-dir "$repo/target" "$t"; done
[ "$seconds" != "--build-only" ] || exit 0

bin="$repo/target/x86_64-unknown-linux-gnu/release"
status=0
for t in "${targets[@]}"; do
  corpus="$repo/target/fuzz-corpus/$t"
  mkdir -p "$corpus" "fuzz/artifacts/$t"
  log="$repo/target/fuzz-corpus/$t.log"
  started="$(mktemp)"
  set +e
  "$bin/$t" "$corpus" "fuzz/seeds/$t" -max_total_time="$seconds" -runs="$runs" -timeout="$timeout_s" \
    -print_final_stats=1 -artifact_prefix="fuzz/artifacts/$t/" -rss_limit_mb=2048 >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  secs=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | grep -o 'in [0-9]*' | grep -o '[0-9]*' || echo "?")
  crashes=$(find "fuzz/artifacts/$t" -type f -newer "$started" 2>/dev/null | wc -l)
  rm -f "$started"
  [ "$rc" -eq 0 ] || crashes=$(( crashes > 0 ? crashes : 1 ))
  echo "fuzz $t: executions $execs, seconds ${secs:-$seconds}, crashes $crashes (exit $rc)"
  [ "$rc" -eq 0 ] || { status=1; tail -40 "$log" >&2; }
done
exit $status
