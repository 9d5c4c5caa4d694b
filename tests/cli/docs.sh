#!/bin/sh
# docs/plugins.md must be what `make docs` generates from the plugins' declarations, and
# every plugin must have its reference there.
. "$(dirname "$0")/../tools/lib.sh"
sh "$TOP/tests/tools/gen-plugin-docs.sh" "$NOFFSET" >"$WORK/plugins.md"
if cmp -s "$WORK/plugins.md" "$TOP/docs/plugins.md"; then
    ok "docs/plugins.md is up to date"
else
    bad "docs/plugins.md is stale: run make docs" "$(diff "$TOP/docs/plugins.md" "$WORK/plugins.md" | head -n 10)"
fi
for p in $("$NOFFSET" plugins | awk '{print $1}'); do
    grep -q "^## \`$p\`" "$TOP/docs/plugins.md" && ok "documented: $p" || bad "not documented: $p"
done
finish
