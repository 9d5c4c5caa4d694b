#!/bin/sh
# `make bench`: runs every tests/bench/*.sh benchmark script in turn (each prints its own
# table).  Benchmarks measure; they never fail on a figure.  BENCH_ONLY=name runs one.
BUILD=${BUILD:-build}
export BUILD
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top" || exit 2
echo "machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo), load $(cut -d' ' -f1-3 /proc/loadavg)"
rc=0
for s in tests/bench/*.sh; do
    [ "$s" = tests/bench/run.sh ] && continue
    name=$(basename "$s" .sh)
    [ -n "${BENCH_ONLY:-}" ] && [ "$BENCH_ONLY" != "$name" ] && continue
    echo
    echo "=== bench: $name"
    sh "$s" || { echo "(bench $name failed)"; rc=1; }
done
exit $rc
