#!/usr/bin/env bash
# Installed semshade works with the source and build trees out of reach: `cmake --install`
# into a temporary prefix, then, in a private mount namespace where both trees are covered by
# empty tmpfs mounts, render with a shipped preset by name, list presets, and let the studio's
# "Save as" write a user preset (Xvfb + xdotool). The binaries must not name the source tree at
# all, and the installed presets must stay untouched.
#
#   tests/install_test.sh BUILD_DIR SOURCE_DIR        (ctest runs it as `install`)
set -euo pipefail
build=$(readlink -f "$1")
src=$(readlink -f "$2")
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }
for tool in unshare mount xvfb-run xdotool strings; do
    command -v "$tool" >/dev/null || fail "$tool is missing (./setup.sh installs it)"
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/semshade-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
case $tmp in "$src"/* | "$build"/*) fail "TMPDIR must lie outside the source and build trees" ;; esac
prefix=$tmp/prefix
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" || fail "cmake --install: $(tail -3 "$tmp/install.log")"

# What an install holds.
for f in bin/semshade share/semshade/scripts/plot_clutter_zoom.py share/semshade/scripts/pareto_plot.py \
    share/man/man1/semshade.1; do
    [ -e "$prefix/$f" ] || fail "$f was not installed"
done
shipped=$(find "$src/presets" -name '*.json' | wc -l)
installed=$(find "$prefix/share/semshade/presets" -name '*.json' | wc -l)
[ "$shipped" -eq "$installed" ] || fail "$installed presets installed, $shipped shipped"
grep -q '^\.SS "semshade render"' "$prefix/share/man/man1/semshade.1" || fail "man page has no 'semshade render' section"
grep -q 'occlusion\\-samples' "$prefix/share/man/man1/semshade.1" || fail "man page lacks the shading flags"
studio=$prefix/bin/semshade-studio
[ -x "$build/bin/semshade-studio" ] && { [ -x "$studio" ] || fail "semshade-studio was built but not installed"; }
for exe in "$prefix"/bin/*; do
    if strings "$exe" | grep -qF "$src/"; then
        fail "$(basename "$exe") names the source tree: $(strings "$exe" | grep -F "$src/" | head -2 | tr '\n' ' ')"
    fi
done
(cd "$prefix/share/semshade/presets" && sha256sum ./*.json) >"$tmp/presets.sha256"

# Inside: both trees hidden; a fresh HOME and caches, so nothing from this user's runs helps.
cat >"$tmp/inside.sh" <<'EOF'
#!/usr/bin/env bash
set -euo pipefail
src=$1 build=$2 prefix=$3 tmp=$4
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }
mount -t tmpfs -o size=1m semshade-hidden "$src"
[ "$build" = "$src" ] || case $build in "$src"/*) ;; *) mount -t tmpfs -o size=1m semshade-hidden "$build" ;; esac
[ -z "$(ls -A "$src")" ] || fail "could not hide $src"
export HOME=$tmp/home XDG_DATA_HOME=$tmp/home/data XDG_CONFIG_HOME=$tmp/home/config XDG_CACHE_HOME=$tmp/home/cache
export POCL_CACHE_DIR=$tmp/home/pocl
unset SEMSHADE_CACHE_DIR
mkdir -p "$HOME" "$POCL_CACHE_DIR"
cd "$tmp"
bin=$prefix/bin
"$bin/semshade" render --scene builtin:sphere --preset semantic-shadows --width 64 --height 48 \
    --out "$tmp/shipped.png" || fail "render with the shipped preset semantic-shadows"
[ -s "$tmp/shipped.png" ] || fail "render wrote no image"
"$bin/semshade" preset list >"$tmp/list.txt"
grep -q "^shipped presets: $prefix/share/semshade/presets\$" "$tmp/list.txt" ||
    fail "preset list does not look in the installed folder: $(tail -2 "$tmp/list.txt")"
grep -qE '^hiv-illustration +shipped' "$tmp/list.txt" || fail "preset list lacks hiv-illustration"

studio=$bin/semshade-studio
[ -x "$studio" ] || { echo "install_test: no studio installed (not built)"; exit 0; }
cat >"$tmp/drive.sh" <<'EOS'
#!/usr/bin/env bash
set -uo pipefail
studio=$1 tmp=$2 log=$2/studio.txt
fail() { echo "install_test: FAIL: $*" >&2; kill "$pid" 2>/dev/null; exit 1; }
wait_for() { # pattern timeout_s
    local end=$((SECONDS + $2))
    until grep -q "$1" "$log"; do
        [ $SECONDS -lt $end ] && kill -0 "$pid" 2>/dev/null || return 1
        sleep 0.2
    done
}
"$studio" --scene builtin:sphere --preset semantic-shadows --width 1280 --height 800 --no-ini >"$log" 2>&1 &
pid=$!
wait_for '^studio: frame 1 ' 300 || fail "no first frame"
xdotool mousemove 640 300
sleep 0.3
# Ctrl+S on a shipped preset must not write it: it opens "Save as" (suggesting a user copy).
xdotool key ctrl+s
sleep 1
xdotool key ctrl+a
xdotool type --delay 30 mine
xdotool key Return
wait_for '^studio: saved ' 30 || fail "Save as did not save"
xdotool key ctrl+q
for _ in $(seq 1 300); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done # a loaded machine is slow
kill -0 "$pid" 2>/dev/null && fail "Ctrl+Q did not quit"
wait "$pid" || fail "studio exited with $?"
EOS
chmod +x "$tmp/drive.sh"
xvfb-run -a -s '-screen 0 1280x800x24' "$tmp/drive.sh" "$studio" "$tmp" ||
    { sed 's/^/  | /' "$tmp/studio.txt" >&2; fail "studio run"; }
saved=$(sed -n 's/^studio: saved //p' "$tmp/studio.txt" | head -1)
[ "$saved" = "$XDG_DATA_HOME/semshade/presets/mine.json" ] || fail "Save as wrote '$saved', not the user preset folder"
"$bin/semshade" preset list | grep -qE '^mine +user' || fail "preset list does not show the user preset"
"$bin/semshade" render --scene builtin:sphere --preset mine --width 32 --height 24 --out "$tmp/mine.png" ||
    fail "render --preset mine"
EOF
chmod +x "$tmp/inside.sh"
if [ "$(id -u)" -eq 0 ]; then ns=(unshare --mount --propagation private); else ns=(unshare --map-root-user --mount --propagation private); fi
"${ns[@]}" true 2>/dev/null ||
    fail "cannot make a private mount namespace (${ns[*]}); in a chroot, / must be a mount point (mount --bind ROOT ROOT)"
"${ns[@]}" "$tmp/inside.sh" "$src" "$build" "$prefix" "$tmp" || fail "run with the trees hidden"
(cd "$prefix/share/semshade/presets" && sha256sum --quiet -c "$tmp/presets.sha256") || fail "installed presets were changed"
echo "install_test: ok (prefix $prefix, source and build trees hidden)"
