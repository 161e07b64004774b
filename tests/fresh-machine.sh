#!/usr/bin/env bash
# The README's two commands on a fresh Debian 12 machine, for real: bootstrap a minimal
# Debian 12 root (debootstrap --variant=minbase), clone this repository's committed HEAD into
# it, and run, as root inside chroot,
#
#   ./setup.sh          must exit 0 and write build/semshade.png, a valid 1280x720 PNG
#   ./setup.sh --test   must exit 0 with "100% tests passed, 0 tests failed out of N"
#
#   tests/fresh-machine.sh [--dir DIR] [--tarball FILE] [--keep]
#
#   --dir DIR       the root is made in a new directory under DIR (default $FRESH_MACHINE_DIR,
#                   else $TMPDIR, else /tmp); it is removed afterwards unless --keep
#   --tarball FILE  reuse a debootstrap tarball (made on the first use); without it every run
#                   downloads the base system afresh
#   --keep          keep the root (unmounted) for a look afterwards
#
# Needs root, debootstrap, git, chroot and unshare on the host. The mirror is the host's own:
# the first bookworm entry of its apt sources (deb822 "URIs:" in /etc/apt/sources.list.d/*.sources,
# or /etc/apt/sources.list), and the root's apt sources are the host's bookworm,
# bookworm-updates and bookworm-security entries, as on an installed machine. Uncommitted
# changes are not tested: the clone is of HEAD. Everything mounted under the root is unmounted
# on every exit, Ctrl-C included, and a root with a mount left is never deleted.
set -euo pipefail

usage() { sed -n '2,22s/^# \{0,1\}//p' "$0"; }
die() {
    echo "fresh-machine: error: $*" >&2
    exit 1
}

parent=${FRESH_MACHINE_DIR:-${TMPDIR:-/tmp}}
tarball=""
keep=0
while [ $# -gt 0 ]; do
    case $1 in
    --dir)
        [ $# -ge 2 ] || die "--dir needs a directory"
        parent=$2
        shift
        ;;
    --tarball)
        [ $# -ge 2 ] || die "--tarball needs a file"
        tarball=$2
        shift
        ;;
    --keep) keep=1 ;;
    -h | --help)
        usage
        exit 0
        ;;
    *)
        echo "fresh-machine: error: unknown argument '$1'" >&2
        usage >&2
        exit 2
        ;;
    esac
    shift
done

[ "$(id -u)" -eq 0 ] || die "must run as root (debootstrap, mount and chroot need it)"
for tool in debootstrap git chroot unshare mount umount; do
    command -v "$tool" >/dev/null || die "$tool is missing on the host (apt-get install debootstrap git util-linux)"
done
repo=$(git -C "$(dirname "$(readlink -f "$0")")" rev-parse --show-toplevel) || die "$0 is not inside a git checkout"
rev=$(git -C "$repo" rev-parse HEAD)
mkdir -p "$parent" || die "cannot create $parent"
parent=$(readlink -f "$parent")
if [ -n "$tarball" ]; then
    mkdir -p "$(dirname "$tarball")"
    tarball="$(readlink -f "$(dirname "$tarball")")/$(basename "$tarball")"
fi

# --- the host's mirror ------------------------------------------------------------------
# "URI SUITE COMPONENTS..." for every enabled deb entry of the host's apt sources.
host_sources() {
    local f
    for f in /etc/apt/sources.list.d/*.sources; do
        [ -r "$f" ] || continue
        awk '
            function flush(  n, m, u, s, i, j) {
                if (types ~ /(^|[ \t])deb([ \t]|$)/ && tolower(enabled) != "no") {
                    n = split(uris, u, /[ \t]+/); m = split(suites, s, /[ \t]+/)
                    for (i = 1; i <= n; i++) for (j = 1; j <= m; j++) if (u[i] != "" && s[j] != "") print u[i], s[j], comps
                }
                types = uris = suites = comps = enabled = ""; key = ""
            }
            /^[ \t]*#/ { next }
            /^[ \t]*$/ { flush(); next }
            /^[ \t]/ { if (key == "uris") uris = uris " " $0; else if (key == "suites") suites = suites " " $0; next }
            {
                key = tolower(substr($0, 1, index($0, ":") - 1)); val = substr($0, index($0, ":") + 1)
                gsub(/^[ \t]+|[ \t]+$/, "", val)
                if (key == "types") types = val; else if (key == "uris") uris = val
                else if (key == "suites") suites = val; else if (key == "components") comps = val
                else if (key == "enabled") enabled = val
            }
            END { flush() }' "$f"
    done
    for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
        [ -r "$f" ] || continue
        sed -e 's/#.*//' -e 's/\[[^]]*\]//' "$f" | awk '$1 == "deb" && NF >= 3 { $1 = ""; sub(/^ /, ""); print }'
    done
}
mapfile -t sources < <(host_sources | awk '$1 ~ /^(https?|file):\/\// && $2 ~ /^bookworm(-updates|-security)?$/')
mirror=""
for s in "${sources[@]}"; do
    read -r uri suite _ <<<"$s"
    if [ "$suite" = bookworm ]; then
        mirror=$uri
        break
    fi
done
[ -n "$mirror" ] || die "no bookworm entry in the host's apt sources (/etc/apt/sources.list.d/*.sources, /etc/apt/sources.list)"

# --- the root, and its cleanup ------------------------------------------------------------
work=$(mktemp -d "$parent/semshade-fresh.XXXXXX")
case $work in *[[:space:]]*) rmdir "$work"; die "the root's path '$work' contains whitespace" ;; esac
root="$work/root"
mkdir "$root"

# Mount points at or below $root, deepest first.
mounts_under() { awk -v r="$root" '$2 == r || index($2, r "/") == 1 { print $2 }' /proc/mounts | sort -r; }
# Processes whose root directory is $root (what the chroot left running: Xvfb, a build).
procs_in_root() {
    local p
    for p in /proc/[0-9]*; do
        [ "$(readlink "$p/root" 2>/dev/null)" = "$root" ] && echo "${p#/proc/}"
    done
    return 0
}
cleanup() {
    local status=$? m pids
    trap - EXIT INT TERM
    local t0=$SECONDS
    pids=$(procs_in_root)
    if [ -n "$pids" ]; then
        echo "fresh-machine: stopping processes left in the root: $(echo "$pids" | tr '\n' ' ')"
        # shellcheck disable=SC2086
        kill -TERM $pids 2>/dev/null || true
        sleep 2
        pids=$(procs_in_root)
        # shellcheck disable=SC2086
        [ -z "$pids" ] || kill -KILL $pids 2>/dev/null || true
        sleep 1
    fi
    for m in $(mounts_under); do
        umount "$m" 2>/dev/null || umount -R "$m" 2>/dev/null || umount -l "$m" ||
            echo "fresh-machine: error: cannot unmount $m" >&2
    done
    if [ -n "$(mounts_under)" ]; then
        echo "fresh-machine: error: still mounted under $root, not removing it: $(mounts_under | tr '\n' ' ')" >&2
        exit 1
    fi
    if [ "$keep" -eq 1 ]; then
        echo "fresh-machine: root kept (nothing mounted) in $root"
    else
        rm -rf --one-file-system "$work"
    fi
    echo "fresh-machine: stage cleanup: $((SECONDS - t0)) s"
    exit "$status"
}
trap cleanup EXIT
trap 'echo "fresh-machine: interrupted" >&2; exit 130' INT
trap 'echo "fresh-machine: terminated" >&2; exit 143' TERM

# run_logged LOG COMMAND...: COMMAND's output to stdout and to LOG, its exit status in
# $cmd_status. It runs in the background and is waited for, so that TERM or Ctrl-C reach this
# script's traps at once (bash runs traps only after a foreground command ends); the cleanup
# then stops what it left in the root.
cmd_status=0
run_logged() {
    local log=$1
    shift
    set +e
    (
        "$@" 2>&1 | tee "$log"
        exit "${PIPESTATUS[0]}"
    ) &
    wait "$!"
    cmd_status=$?
    set -e
}

summary=()
stage_start=0
stage() { # NAME: starts a stage, ending the previous one
    stage_end
    stage_name=$1
    stage_start=$SECONDS
    echo "fresh-machine: === $stage_name ==="
}
stage_name=""
stage_end() {
    [ -n "$stage_name" ] || return 0
    local line="stage $stage_name: $((SECONDS - stage_start)) s"
    echo "fresh-machine: $line"
    summary+=("$line")
    stage_name=""
}
total_start=$SECONDS

echo "fresh-machine: repository $repo at $rev"
[ -z "$(git -C "$repo" status --porcelain --untracked-files=no)" ] ||
    echo "fresh-machine: note: uncommitted changes in $repo are not part of this run (the root gets HEAD)"
echo "fresh-machine: mirror $mirror (from the host's apt sources); root $root"

stage "debootstrap"
if [ -n "$tarball" ] && [ ! -s "$tarball" ]; then
    echo "fresh-machine: making the debootstrap tarball $tarball"
    run_logged "$work/tarball.log" debootstrap --variant=minbase --make-tarball="$tarball.part" bookworm \
        "$work/tarball-tmp" "$mirror"
    [ "$cmd_status" -eq 0 ] || die "debootstrap --make-tarball failed (exit $cmd_status, mirror $mirror)"
    mv "$tarball.part" "$tarball"
    rm -rf --one-file-system "$work/tarball-tmp"
fi
if [ -n "$tarball" ]; then
    echo "fresh-machine: unpacking $tarball"
    run_logged "$work/debootstrap.log" debootstrap --variant=minbase --unpack-tarball="$tarball" bookworm "$root" "$mirror"
else
    run_logged "$work/debootstrap.log" debootstrap --variant=minbase bookworm "$root" "$mirror"
fi
[ "$cmd_status" -eq 0 ] || die "debootstrap failed (exit $cmd_status, mirror $mirror; see the lines above)"

stage "configure"
{
    for s in "${sources[@]}"; do
        read -r uri suite comps <<<"$s"
        echo "deb $uri $suite ${comps:-main}"
    done
} >"$root/etc/apt/sources.list"
sed 's/^/fresh-machine:   apt: /' "$root/etc/apt/sources.list"
cp -L /etc/resolv.conf "$root/etc/resolv.conf"
# No init runs in a chroot: package scripts must not start services there.
printf '#!/bin/sh\nexit 101\n' >"$root/usr/sbin/policy-rc.d"
chmod 755 "$root/usr/sbin/policy-rc.d"
bind() { # host path, mounted at the same path in the root
    mkdir -p "$root$1"
    mount --bind "$1" "$root$1"
    mount --make-private "$root$1"
}
# The root is a mount point of its own, as / is on a real machine (and in systemd-nspawn): tests
# that make a private mount namespace (the install test) change the propagation of /, which
# fails on a plain directory.
mount --bind "$root" "$root"
mount --make-private "$root"
bind /proc
bind /sys
bind /dev
bind /dev/pts
if mountpoint -q /dev/shm; then bind /dev/shm; fi
mounts_under | sed 's/^/fresh-machine:   mounted: /'

stage "clone"
git clone -q --no-hardlinks "$repo" "$root/root/semshade"
git -C "$root/root/semshade" -c advice.detachedHead=false checkout -q --detach "$rev"
echo "fresh-machine: cloned $(git -C "$root/root/semshade" log -1 --format='%h %s')"

# A login-like environment for root in the root, nothing inherited from this shell.
in_root() { # COMMAND: runs COMMAND with bash in /root/semshade inside the root
    env -i HOME=/root USER=root LOGNAME=root SHELL=/bin/bash TERM=dumb \
        PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
        "$(command -v chroot)" "$root" /bin/bash -c "cd /root/semshade && $1"
}

stage "./setup.sh"
run_logged "$work/setup.log" in_root './setup.sh'
run_status=$cmd_status
echo "fresh-machine: ./setup.sh exit status $run_status"

stage "png check"
cat >"$root/tmp/fresh-machine-png.py" <<'EOF'
import struct, sys, zlib
path, want_w, want_h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
try:
    data = open(path, "rb").read()
except OSError as e:
    sys.exit(f"{path}: {e.strerror}")
if data[:8] != b"\x89PNG\r\n\x1a\n":
    sys.exit(f"{path}: not a PNG (bad signature)")
pos, chunks, size = 8, [], None
while pos < len(data):
    if pos + 12 > len(data):
        sys.exit(f"{path}: truncated chunk at byte {pos}")
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if len(body) != n or struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])[0] != zlib.crc32(kind + body):
        sys.exit(f"{path}: chunk {kind!r} at byte {pos} is truncated or fails its CRC")
    if kind == b"IHDR":
        size = struct.unpack(">II", body[:8])
    chunks.append(kind)
    pos += 12 + n
if not chunks or chunks[0] != b"IHDR" or chunks[-1] != b"IEND" or b"IDAT" not in chunks:
    sys.exit(f"{path}: chunks out of order: {[c.decode() for c in chunks]}")
from PIL import Image
with Image.open(path) as im:
    im.load()  # decodes every row
    mode = im.mode
if size != (want_w, want_h):
    sys.exit(f"{path}: valid PNG but {size[0]}x{size[1]}, expected {want_w}x{want_h}")
print(f"{path}: valid PNG, {size[0]}x{size[1]}, {mode}, {len(data)} bytes")
EOF
png_status=0
png_line=$(in_root '/usr/bin/python3 /tmp/fresh-machine-png.py build/semshade.png 1280 720' 2>&1) || png_status=$?
echo "fresh-machine: $png_line"

stage "./setup.sh --test"
# In its own network namespace: a chroot shares the host's abstract unix sockets, so the
# tests' "xvfb-run -a" could pick an X display number that a host Xvfb holds (and a host
# test could collide with ours). apt is not needed here: ./setup.sh installed everything.
run_logged "$work/test.log" unshare --net /bin/sh -c 'ip link set lo up 2>/dev/null; exec "$@"' sh \
    env -i HOME=/root USER=root LOGNAME=root SHELL=/bin/bash TERM=dumb \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    "$(command -v chroot)" "$root" /bin/bash -c 'cd /root/semshade && ./setup.sh --test'
test_status=$cmd_status
echo "fresh-machine: ./setup.sh --test exit status $test_status"

stage "ctest check"
# The studio's idle CPU, from the suite's own log (before "ctest -N" replaces that log).
idle=$(grep -h 'CPU while converged' "$root/root/semshade/build/Testing/Temporary/LastTest.log" 2>/dev/null || true)
[ -z "$idle" ] || echo "fresh-machine: $idle"
ctest_line=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$work/test.log" | tail -1 || true)
total=$(in_root 'ctest --test-dir build -N 2>/dev/null' | sed -n 's/^Total Tests: \([0-9]*\)$/\1/p' || true)
ctest_ok=0
if [[ $ctest_line =~ ^100%\ tests\ passed,\ 0\ tests\ failed\ out\ of\ ([0-9]+)$ ]] &&
    [ "${BASH_REMATCH[1]}" = "${total:-x}" ] && [ "$total" -gt 0 ] &&
    ! grep -q 'The following tests did not run' "$work/test.log"; then
    ctest_ok=1
fi
echo "fresh-machine: ctest summary: ${ctest_line:-none} (ctest -N lists ${total:-no} tests)"
stage_end

echo "fresh-machine: ---- summary ($rev) ----"
for line in "${summary[@]}"; do echo "fresh-machine: $line"; done
echo "fresh-machine: total $((SECONDS - total_start)) s"
echo "fresh-machine: ./setup.sh exit status $run_status"
echo "fresh-machine: png: $png_line"
echo "fresh-machine: ./setup.sh --test exit status $test_status"
echo "fresh-machine: ctest: ${ctest_line:-no summary line}"
[ -z "$idle" ] || echo "fresh-machine: $idle"
failed=()
[ "$run_status" -eq 0 ] || failed+=("./setup.sh exited $run_status")
[ "$png_status" -eq 0 ] || failed+=("build/semshade.png: $png_line")
[ "$test_status" -eq 0 ] || failed+=("./setup.sh --test exited $test_status")
[ "$ctest_ok" -eq 1 ] || failed+=("ctest summary is not 100% of all ${total:-?} tests: ${ctest_line:-none}")
if [ "${#failed[@]}" -gt 0 ]; then
    echo "fresh-machine: FAIL: $(IFS=';'; echo "${failed[*]}")" >&2
    exit 1
fi
echo "fresh-machine: ok"
