#!/bin/sh
# ns per call of the exact predicates on random and near-degenerate input
# (tests/bench/bench_predicates.c); run by `make bench` through tests/bench/run.sh.
BUILD=${BUILD:-build}
bin="$BUILD/bench/bench_predicates"
if [ ! -x "$bin" ]; then
    echo "predicates: $bin is missing (make $bin)" >&2
    exit 1
fi
echo "exact predicates, ns per call (input families: tests/bench/bench_predicates.c)"
"$bin" "${PRED_BENCH_SECONDS:-0.3}"
