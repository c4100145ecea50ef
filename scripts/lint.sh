#!/usr/bin/env bash
# Lint the tree (CI runs it after the tests, through scripts/bootstrap.sh lint):
#   scripts/lint.sh [format] [python] [tidy]    (default: all three)
# format: clang-format --dry-run --Werror over our C++ (.clang-format);
# python: pyflakes3 over our Python; tidy: clang-tidy (.clang-tidy) over the
# library, meshing and driver sources, using $ANXFSI_BUILD_DIR (default
# build/): configured there if needed, after generating the FFCx headers
# our sources include. Every finding is an error. Each part reports its time.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
jobs=${ANXFSI_JOBS:-$(nproc)}
cd "$here"

# Our sources only: never build folders, never FFCx output.
cxx_sources() {
  find cpp tests meshing bench \( -name '*.cpp' -o -name '*.h' \) -print0
}

lint_format() {
  cxx_sources | xargs -0 clang-format --dry-run --Werror
}

lint_python() {
  find forms postprocess tests scripts meshing bench -name '*.py' -print0 |
    xargs -0 pyflakes3
}

lint_tidy() {
  if [ ! -f "$build/compile_commands.json" ]; then
    cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$build" --target anxfsi_forms -j "$jobs" >/dev/null
  # The library, meshing and driver translation units of the compile
  # database; their own headers are checked through .clang-tidy's filter.
  sed -n 's/^ *"file": "\(.*\)",\{0,1\}$/\1/p' "$build/compile_commands.json" |
    grep -E "^$here/(cpp|meshing)/.*\.cpp\$" | sort -u |
    xargs -P "$jobs" -n 1 clang-tidy --quiet -p "$build" 2>&1 |
    grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$' |
    tee "$build/clang-tidy.log"
  # xargs fails if any clang-tidy did (findings are errors, .clang-tidy).
  local codes=("${PIPESTATUS[@]}")
  [ "${codes[3]}" -eq 0 ]
}

parts=("$@")
((${#parts[@]})) || parts=(format python tidy)
status=0
for part in "${parts[@]}"; do
  case "$part" in
    format | python | tidy) ;;
    *)
      echo "usage: scripts/lint.sh [format] [python] [tidy]" >&2
      exit 2 ;;
  esac
  start=$SECONDS
  if "lint_$part"; then
    echo "anxfsi: lint $part ok ($((SECONDS - start)) s)"
  else
    echo "anxfsi: lint $part FAILED ($((SECONDS - start)) s)" >&2
    status=1
  fi
done
exit $status
