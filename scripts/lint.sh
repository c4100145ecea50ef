#!/usr/bin/env bash
# Lint the tree (CI runs it after the tests, through scripts/bootstrap.sh lint):
#   scripts/lint.sh [format] [python] [petsc] [tidy]    (default: all four)
# format: clang-format --dry-run --Werror over our C++ (.clang-format);
# python: pyflakes3 over our Python; petsc: every PETSc call of cpp/ checked
# (below); tidy: clang-tidy (.clang-tidy, scripts/tidy.py) over the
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

# Every PETSc call of the library and drivers has its error code checked
# (ANXFSI_PETSC_CHECK, core/petsc_check.h; PetscCall inside PETSc's own
# callbacks): no statement may start with a bare PETSc call. (The tests'
# and benchmarks' set-up calls are not held to it.)
lint_petsc() {
  find cpp \( -name '*.cpp' -o -name '*.h' \) -print0 | xargs -0 awk '
    FNR == 1 { prev = "" }
    /^[ \t]*(KSP|PC|Vec|Mat|IS|SNES|Petsc)[A-Za-z]*\(/ &&
      !/^[ \t]*Petsc(Call|Function)/ &&
      prev !~ /(ANXFSI_PETSC_CHECK(_OPTIONS)?|PetscCall)\($/ {
      print FILENAME ":" FNR ": PETSc error code not checked: " $0
      bad = 1
    }
    { prev = $0 }
    END { exit bad }'
}

lint_tidy() {
  if [ ! -f "$build/compile_commands.json" ]; then
    cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$build" --target anxfsi_forms -j "$jobs" >/dev/null
  # The library, meshing and driver units, grouped by target (scripts/tidy.py);
  # their own headers are checked through .clang-tidy's filter.
  /usr/bin/python3 "$here/scripts/tidy.py" "$build" "$here" "$jobs" 2>&1 |
    tee "$build/clang-tidy.log"
  [ "${PIPESTATUS[0]}" -eq 0 ]
}

parts=("$@")
((${#parts[@]})) || parts=(format python petsc tidy)
status=0
for part in "${parts[@]}"; do
  case "$part" in
    format | python | petsc | tidy) ;;
    *)
      echo "usage: scripts/lint.sh [format] [python] [petsc] [tidy]" >&2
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
