#!/bin/sh
# Names the Debian package behind every missing build dependency, then fails.
missing=""
have_header() { printf '#include <%s>\n' "$1" | ${CC:-cc} -E -x c - >/dev/null 2>&1; }
have_header ltdl.h || missing="$missing libltdl-dev"
have_header cjson/cJSON.h || missing="$missing libcjson-dev"
if [ -n "$missing" ]; then
    echo "noffset: missing Debian packages:$missing (install: apt-get install -y$missing)" >&2
    exit 1
fi
exit 0
