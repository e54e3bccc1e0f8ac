#!/usr/bin/env bash
# Fuzzing of the FMI C API (docs/reliability.md).
#
#   scripts/fuzz.sh smoke [seconds]   bounded run of each target (default 45 s;
#                                     fmi3_calls, the FMI 3.0 calls, half of it)
#                                     from the committed seeds, then the corpus
#                                     replayed through the packaged libraries
#                                     (build/*.fmu, build/fmi3/*.fmu); part of
#                                     scripts/test.sh
#   scripts/fuzz.sh campaign SECONDS  long run of each target on the
#                                     persistent corpus fuzz/corpus/<target>
#   scripts/fuzz.sh replay            replay fuzz/seeds and fuzz/corpus through
#                                     the packaged libraries
#
# cargo-fuzz needs nightly flags (-Zsanitizer=address, sanitizer coverage);
# RUSTC_BOOTSTRAP=1 lets the stable toolchain accept them. AddressSanitizer
# and LeakSanitizer instrument the fuzz binary, the FMU code compiled into it
# and the harness; the standard library itself is not instrumented
# (--build-std would need the rust-src component).
set -euo pipefail
cd "$(dirname "$0")/.."
export RUSTC_BOOTSTRAP=1
mode=${1:-smoke}
targets=(fmi_calls deserialize fmi3_calls)
bin=fuzz/target/x86_64-unknown-linux-gnu/release

build() {
  (cd fuzz && cargo fuzz build --release --sanitizer address)
}

replay() {
  # The same interpreter on the shipped libraries (dlopen), still under
  # ASan/LSan of the harness binary: leaks of the packaged code are seen.
  for t in "${targets[@]}"; do
    dirs=()
    for d in "$@"; do [ -d "$d/$t" ] && dirs+=("$d/$t"); done
    [ ${#dirs[@]} -gt 0 ] && "$bin/replay_packaged" "$t" "${dirs[@]}"
  done
}

case "$mode" in
  smoke)
    secs=${2:-45}
    build
    work=$(mktemp -d)
    trap 'rm -rf "$work"' EXIT
    for t in "${targets[@]}"; do
      # libFuzzer stops at start-up on a missing folder; an empty one would
      # fuzz from nothing. Either is a broken smoke run, not "found nothing".
      if ! compgen -G "fuzz/seeds/$t/*" >/dev/null; then
        echo "fuzz: the seed folder fuzz/seeds/$t is missing or empty" >&2
        exit 1
      fi
      mkdir -p "$work/corpus/$t" "$work/artifacts/$t"
      # The FMI 3.0 target shares the FMI 2.0 one's machinery (the same
      # export layer underneath): half the time keeps CI's smoke run short.
      t_secs=$secs
      if [ "$t" = fmi3_calls ]; then t_secs=$(( secs / 2 > 5 ? secs / 2 : 5 )); fi
      # -timeout: a single input running 10 s is a finding (a hang).
      status=0
      "$bin/$t" -max_total_time="$t_secs" -timeout=10 -rss_limit_mb=4096 \
        -print_final_stats=1 -artifact_prefix="$work/artifacts/$t/" \
        "$work/corpus/$t" "fuzz/seeds/$t" >"$work/$t.log" 2>&1 || status=$?
      grep -E '^(#[0-9]+[[:space:]]+DONE|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)' "$work/$t.log" || true
      if compgen -G "$work/artifacts/$t/*" >/dev/null; then
        echo "fuzz: $t found a failing input:"; ls "$work/artifacts/$t"
        for f in "$work/artifacts/$t"/*; do "$bin/$t" "$f" 2>&1 | tail -40; done
        exit 1
      fi
      # The normal end of a -max_total_time run: exit 0 after its DONE line.
      # Anything else (a start-up error, a crash that wrote no artifact)
      # fails the smoke run.
      if [ "$status" -ne 0 ] || ! grep -qE '^#[0-9]+[[:space:]]+DONE' "$work/$t.log"; then
        echo "fuzz: $t ended abnormally (exit status $status, no artifact):" >&2
        tail -40 "$work/$t.log" >&2
        exit 1
      fi
    done
    replay "$work/corpus" fuzz/seeds
    echo "fuzz: smoke run of ${targets[*]} (${secs} s each, fmi3_calls half) found nothing"
    ;;
  campaign)
    secs=${2:?seconds}
    build
    for t in "${targets[@]}"; do
      mkdir -p "fuzz/corpus/$t" "fuzz/artifacts/$t"
      "$bin/$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=4096 \
        -print_final_stats=1 -artifact_prefix="fuzz/artifacts/$t/" \
        "fuzz/corpus/$t" "fuzz/seeds/$t" > "fuzz/campaign-$t.log" 2>&1 || true
      grep -E '^#[0-9]+[[:space:]]+DONE' "fuzz/campaign-$t.log" || tail -5 "fuzz/campaign-$t.log"
    done
    ;;
  replay)
    build
    replay fuzz/seeds fuzz/corpus
    ;;
  *) echo "usage: $0 smoke [seconds] | campaign SECONDS | replay" >&2; exit 2 ;;
esac
