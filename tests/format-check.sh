#!/usr/bin/env bash
# Checks that the project's C++ and OpenCL C sources are formatted as .clang-format says, without
# changing any file (clang-format --dry-run --Werror): the .ci/run "format" stage.
#
#   tests/format-check.sh            every tracked *.cpp *.hpp *.h *.cl under app core kernels tests
#   tests/format-check.sh FILE...    only these files (e.g. the ones a change touches)
#
# Exit status 0 when every file is formatted, 1 when one is not (clang-format names the file,
# line and column of each difference), 2 when clang-format is missing. The version is pinned to
# Debian 12's (clang-format 14): other versions format some constructs differently. To fix a
# file: clang-format -i FILE.
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."

formatter=${CLANG_FORMAT:-}
if [ -z "$formatter" ]; then
    for candidate in clang-format-14 clang-format; do
        if command -v "$candidate" >/dev/null 2>&1; then
            formatter=$candidate
            break
        fi
    done
fi
if [ -z "$formatter" ]; then
    echo "format-check: clang-format not found (Debian 12: apt-get install clang-format)" >&2
    exit 2
fi
if ! "$formatter" --version | grep -q 'version 14\.'; then
    echo "format-check: warning: $("$formatter" --version) is not clang-format 14; results may differ" >&2
fi

files=()
if [ "$#" -gt 0 ]; then
    files=("$@")
elif git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    while IFS= read -r -d '' f; do files+=("$f"); done < <(git ls-files -z -- \
        'app/*.cpp' 'app/*.hpp' 'app/*.h' 'app/*.cl' 'core/*.cpp' 'core/*.hpp' 'core/*.h' 'core/*.cl' \
        'kernels/*.cpp' 'kernels/*.hpp' 'kernels/*.h' 'kernels/*.cl' \
        'tests/*.cpp' 'tests/*.hpp' 'tests/*.h' 'tests/*.cl')
else
    # A source tree without git (a tarball): the same set by file name.
    while IFS= read -r -d '' f; do files+=("$f"); done < <(find app core kernels tests -type f \
        \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cl' \) -print0 | sort -z)
fi
if [ "${#files[@]}" -eq 0 ]; then
    echo "format-check: no files to check" >&2
    exit 1
fi

# One clang-format process per 32 files: its stderr names every unformatted line; collect the
# file names so the summary says which files to fix.
log=$(mktemp)
trap 'rm -f "$log"' EXIT
bad=()
for ((i = 0; i < ${#files[@]}; i += 32)); do
    chunk=("${files[@]:i:32}")
    if ! "$formatter" --dry-run --Werror --style=file "${chunk[@]}" 2>"$log"; then
        cat "$log" >&2
        while IFS= read -r f; do bad+=("$f"); done < <(sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error:.*/\1/p' \
            "$log" | sort -u)
    fi
done
if [ "${#bad[@]}" -gt 0 ]; then
    echo "format-check: ${#bad[@]} of ${#files[@]} files are not formatted (clang-format -i FILE):" >&2
    printf '  %s\n' "${bad[@]}" >&2
    exit 1
fi
echo "format-check: ${#files[@]} files formatted as .clang-format says"
