#!/bin/sh
# End to end: every shipped pipeline on every shared geometry of its dimension, with the
# sidecar's suggested sizes.  Each output must pass `noffset check` (as the pipeline's
# check requires) AND the independent checker ../shared/tools/verify/verify.py.
. "$(dirname "$0")/../tools/lib.sh"
GEO="$SHARED/geometry"
VERIFY="$SHARED/tools/verify/verify.py"
[ -d "$GEO" ] || { echo "no shared geometries at $GEO"; exit 1; }
# Known open cases, as "pipeline:geometry" (none at present).  They still run, with a short
# budget, and are reported as XFAIL; one that starts to pass is reported as XPASS so the
# entry can go.
XFAIL=""
is_xfail() { case " $XFAIL " in *" $1 "*) return 0 ;; esac; return 1; }
for pipe in "$TOP"/pipelines/*.json; do
    pname=$(basename "$pipe" .json)
    dim=$($PY -c "import json,sys; print(json.load(open(sys.argv[1]))['dimension'])" "$pipe")
    # pipelines over point sets (.node input) are exercised by their own tests
    case "$pname" in *-delaunay) continue ;; esac
    # sliver suppression leaves listed deviations from Delaunay: tests/e2e/3d-slivers.sh
    case "$pname" in *-slivers) continue ;; esac
    req=$($PY -c "import json,sys; print(json.load(open(sys.argv[1])).get('check',{}).get('require','none'))" "$pipe")
    for geo in "$GEO"/*.poly; do
        g=$(basename "$geo" .poly)
        gd=$($PY -c "import json,sys; print(json.load(open(sys.argv[1]))['dimension'])" "${geo%.poly}.json")
        [ "$gd" = "$dim" ] || continue
        out="$WORK/$pname-$g.msh"
        if is_xfail "$pname:$g"; then
            if timeout 20 "$NOFFSET" run "$pipe" -i "$geo" -o "$out" -q >"$WORK/log" 2>&1 &&
                "$NOFFSET" check "$out" --geometry "$geo" --require "$req" >/dev/null 2>&1; then
                echo "  XPASS $pname on $g (remove it from XFAIL)"
            else
                echo "  XFAIL $pname on $g (known open, issue 8)"
            fi
            continue
        fi
        if ! timeout 300 "$NOFFSET" run "$pipe" -i "$geo" -o "$out" -q >"$WORK/log" 2>&1; then
            bad "$pname on $g: run failed" "$(tail -n 3 "$WORK/log")"
            continue
        fi
        ok "$pname on $g: ran (check: $req)"
        creq=$req
        [ "$creq" = none ] && creq=valid
        if "$NOFFSET" check "$out" --geometry "$geo" --require "$creq" >"$WORK/chk" 2>&1; then
            ok "$pname on $g: noffset check --require $creq"
        else
            bad "$pname on $g: noffset check --require $creq" "$(tail -n 12 "$WORK/chk")"
        fi
        # the independent checker: BMCDT where the pipeline promises it, else validity
        if [ "$req" = bmcdt ]; then
            "$PY" "$VERIFY" "$out" --summary-line >"$WORK/v" 2>&1
            vrc=$?
        else
            "$PY" "$VERIFY" "$out" --summary-line --skip-delaunay >"$WORK/v" 2>&1
            vrc=$?
        fi
        if [ $vrc -eq 0 ]; then ok "$pname on $g: verify.py $(tail -n 1 "$WORK/v" | cut -c1-60)"; else bad "$pname on $g: verify.py" "$(tail -n 3 "$WORK/v")"; fi
    done
done
finish
