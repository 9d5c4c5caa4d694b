#!/bin/sh
# Runs the test suites and ends with one line "N passed, N failed".
#   tests/run.sh unit   the cmocka unit tests only
#   tests/run.sh all    unit tests, then every tests/<suite>/*.sh script
# Each script is one test group; it prints its own "ok"/"FAIL" lines and exits non-zero
# when any of its cases failed.  Unit binaries are cmocka programs.
BUILD=${BUILD:-build}
export BUILD
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top" || exit 2
pass=0
fail=0
failed=""
run_one() { # name command...
    name=$1
    shift
    log=$(mktemp)
    t0=$(date +%s)
    if "$@" >"$log" 2>&1; then
        pass=$((pass + 1))
        echo "ok   $name ($(($(date +%s) - t0)) s)"
    else
        fail=$((fail + 1))
        failed="$failed $name"
        echo "FAIL $name ($(($(date +%s) - t0)) s)"
        sed 's/^/    | /' "$log" | tail -n 40
    fi
    rm -f "$log"
}
# VALGRIND=1: each unit binary under memcheck; NOF_TEST_QUICK tells the tests to use
# their smaller randomized sizes, which valgrind's 30x slowdown needs.
vg=""
if [ -n "${VALGRIND:-}" ]; then
    vg="valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite"
    export NOF_TEST_QUICK=1
fi
for t in $(find "$BUILD/tests/unit" "$BUILD/tests/plugins" -type f -perm -u+x 2>/dev/null | sort); do
    run_one "unit/${t#"$BUILD"/tests/}" $vg "$t"
done
if [ "${1:-all}" = all ]; then
    for s in $(ls tests/*/*.sh 2>/dev/null | grep -v -e '^tests/tools/' -e '^tests/bench/' | sort); do
        run_one "${s#tests/}" sh "$s"
    done
fi
[ -z "$failed" ] || echo "failed:$failed"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
