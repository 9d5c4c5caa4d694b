#!/bin/sh
# Makes sure the Debian packages a goal needs are installed: installs the missing ones
# when run as root (apt-get), otherwise names them and fails.
#   check-deps.sh build   host, library and plugins
#   check-deps.sh test    + unit tests (cmocka, GMP), the independent checker, valgrind
#   check-deps.sh bench   + the peers the benchmarks compare against
set -u
need="libltdl-dev libcjson-dev pkg-config"
case "${1:-build}" in
test) need="$need libcmocka-dev libgmp-dev python3-numpy python3-scipy python3-meshio python3-vtk9 valgrind" ;;
bench) need="$need libcmocka-dev libgmp-dev python3-numpy python3-scipy python3-meshio tetgen libcgal-dev time" ;;
esac
missing=""
for p in $need; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "noffset: installing missing Debian packages:$missing" >&2
    export DEBIAN_FRONTEND=noninteractive
    if { apt-get update -qq && apt-get install -y -qq $missing; } >/tmp/noffset-apt.log 2>&1; then
        exit 0
    fi
    echo "noffset: apt-get failed installing:$missing (log: /tmp/noffset-apt.log)" >&2
    exit 1
fi
echo "noffset: missing Debian packages:$missing (install them: apt-get install -y$missing)" >&2
exit 1
