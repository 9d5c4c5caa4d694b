# Shared helpers of the script tests (sourced).  Each test script counts its cases and
# exits non-zero when any failed, so tests/run.sh sees one verdict per script.
BUILD=${BUILD:-build}
TOP=$(cd "$(dirname "$0")/../.." && pwd)
NOFFSET="$TOP/$BUILD/bin/noffset"
SHARED=$(cd "$TOP/.." && pwd)/shared
PY=/usr/bin/python3
T_PASS=0
T_FAIL=0
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

ok() { T_PASS=$((T_PASS + 1)); echo "  ok   $1"; }
bad() { T_FAIL=$((T_FAIL + 1)); echo "  FAIL $1"; [ -n "${2:-}" ] && printf '%s\n' "$2" | sed 's/^/       | /' | head -n 20; }

# expect_run NAME WANT_EXIT WANT_STDERR_SUBSTRING CMD...  (substring may be empty)
expect_run() {
    name=$1 want=$2 msg=$3
    shift 3
    "$@" >"$WORK/out" 2>"$WORK/err"
    rc=$?
    if [ "$rc" -ne "$want" ]; then
        bad "$name (exit $rc, want $want)" "$(cat "$WORK/err" "$WORK/out" | tail -n 5)"
        return 1
    fi
    if [ -n "$msg" ] && ! grep -qF -- "$msg" "$WORK/err"; then
        bad "$name (stderr lacks: $msg)" "$(cat "$WORK/err" | tail -n 5)"
        return 1
    fi
    ok "$name"
    return 0
}

# A failing command must print exactly one line on stderr.
one_line_error() {
    name=$1
    n=$(wc -l <"$WORK/err")
    if [ "$n" -eq 1 ]; then ok "$name: one-line error"; else bad "$name: $n lines on stderr" "$(cat "$WORK/err")"; fi
}

finish() {
    echo "$T_PASS passed, $T_FAIL failed"
    [ "$T_FAIL" -eq 0 ]
}
