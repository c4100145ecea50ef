#!/usr/bin/env bash
# Every XDMF file of the stored run folders (and of any folder given) opens in
# ParaView and renders to non-empty PNGs through postprocess/render_views.py.
# Without pvpython (Debian package paraview, not installed by default) the
# test reports the skip and exits 77, which ctest shows as skipped.
# Usage: test_pvpython.sh SOURCE_DIR WORK_DIR [MORE_RUN_FOLDERS...]
set -u
src=$1 work=$2
shift 2
if ! command -v pvpython >/dev/null; then
  echo "skipped: pvpython is not installed (apt-get install paraview to run this test)"
  exit 77
fi
mapfile -t files < <(find "$src/tests/data/runs" "$@" -name '*.xdmf' | sort)
[ "${#files[@]}" -gt 0 ] || { echo "FAIL: no XDMF file found"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
pvpython "$src/postprocess/render_views.py" "${files[@]}" -o "$work" || exit 1
for f in "${files[@]}"; do
  stem=$(basename "$(dirname "$f")")_$(basename "$f" .xdmf)
  for view in front dome; do
    [ -s "$work/${stem}_$view.png" ] || { echo "FAIL: no ${stem}_$view.png"; exit 1; }
  done
done
echo "ok: ${#files[@]} XDMF files rendered"
