#!/usr/bin/env bash
# Memcheck of every packed FMU: runs tests/rust/memory.rs (instance lifecycles in each FMU's
# configurations, FMU-state cycles and the cross-model refusals) under valgrind and fails on any
# memory error or on definitely or indirectly lost bytes. Usage: tests/checks/valgrind.sh [CYCLES]
# (default 300; the full check is tests/checks/valgrind.sh 10000). Needs the packed FMUs (cargo run
# --release -p export) in $MR_SEAT_DIST (default dist/); builds in $CARGO_TARGET_DIR (default
# target/).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
cycles=${1:-300}
dist=${MR_SEAT_DIST:-$root/dist}
target=${CARGO_TARGET_DIR:-$root/target}
if ! command -v valgrind >/dev/null; then
    echo "valgrind is not installed (Debian: apt-get install -y valgrind)" >&2
    exit 1
fi
cargo build --release -q -p integration-tests --example memory
# The FMUs it covers: every model the code packs (integration_tests::fmus, from mr_seat_fmu::MODELS).
mapfile -t fmus < <("$target/release/examples/memory" --list)
[[ ${#fmus[@]} -gt 0 ]] || { echo "the memory example lists no FMU" >&2; exit 1; }
for id in "${fmus[@]}"; do
    f=$dist/$id.fmu
    [[ -f $f ]] || { echo "$f is missing: run \`cargo run --release -p export\` first" >&2; exit 1; }
done
# The packed FMUs carry a binary without debug info; check the same code built with it (profile
# release keeps debug = 1), packed as given, so that valgrind reports file and line.
cargo build --release -q --lib -p mr-seat-fmu
debug_dist=$target/valgrind-dist
cargo run --release -q -p export -- --library "$target/release/libmr_seat_fmu.so" --out "$debug_dist" >/dev/null
export MR_SEAT_DIST=$debug_dist
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
    --errors-for-leak-kinds=definite,indirect --error-exitcode=1 --log-file="$log" \
    "$target/release/examples/memory" "$cycles" || status=$?
grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|in use at exit" "$log" | sed 's/^==[0-9]*== */  /'
if [[ $status -ne 0 ]]; then
    echo "valgrind: memory errors or leaks (exit $status); the full report:" >&2
    cat "$log" >&2
    exit "$status"
fi
# A clean exit must also say so: no errors, nothing definitely or indirectly lost.
grep -q "ERROR SUMMARY: 0 errors" "$log"
if grep -qE "(definitely|indirectly) lost: [1-9]" "$log"; then
    echo "valgrind: definitely or indirectly lost bytes" >&2
    exit 1
fi
echo "valgrind: clean ($cycles cycles per FMU: ${fmus[*]})"
