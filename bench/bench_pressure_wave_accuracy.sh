#!/usr/bin/env bash
# Accuracy against cost on the pressure-wave tube: the peak radial
# displacement u_x(A) (inner wall, mid-length) and its time, over time step
# and mesh level, against the wall time of the run.
#
# The reference is the finest run: level C at dt = 0.05 ms (the paper's), to
# be given as REFERENCE=<run folder> (e.g. a full `anxfsi run
# cases/pressure_wave_C.toml`); without it the finest run of the table is
# the reference and its own row reads 0.
#
# Usage: bench/bench_pressure_wave_accuracy.sh [RANKS]   (1)
#   LEVELS="tiny mid" (mid: 1.4 mm core, 3 wall layers, set through
#   [mesh.sizes]; C itself is the reference), DTS_tiny, DTS_mid (ms).
#   C-2 and C-1 are level C's recipe (boundary layer 0.1 h first, h total,
#   growth 1.2; wall layers ~2.8 mm / h) at h = 0.70 sqrt(2)^k mm: 1.40 mm
#   with 2 wall layers, 0.99 mm with 3. With C they make one refinement
#   family (ratio sqrt 2), e.g. LEVELS="C-2 C-1" DTS_C_2=0.05 DTS_C_1=0.05.
#   WALL (1): the wall's displacement degree. The tables in docs/ are of
#   the P1 wall (the family above); WALL=2 names its runs LEVEL_p2_dtDT.
# Every run goes to t = 9 ms (the peak at A is near 7 ms); finished runs are
# kept, so LEVELS="" only prints the table of the runs already there.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
ranks=${1:-1}
out=${ANXFSI_RESULTS:-$here/results}/bench/pressure_wave_accuracy
levels=${LEVELS-tiny mid}
wall=${WALL:-1}
suffix=$([ "$wall" = 1 ] || echo "_p$wall")
mpirun=(mpirun --allow-run-as-root --oversubscribe -n "$ranks")
mkdir -p "$out"

# The overrides of a level, into the array `level`.
set_level() {
  case $1 in
    tiny) level=(--set mesh.level=tiny) ;;
    mid) level=(--set mesh.level=tiny --set mesh.sizes.core_size=1.4
      --set mesh.sizes.bl_first_layer=0.14 --set mesh.sizes.bl_total=1.4
      --set mesh.sizes.bl_growth=1.2 --set mesh.sizes.solid_layers=3) ;;
    C-2) level=(--set mesh.level=C --set mesh.sizes.core_size=1.4
      --set mesh.sizes.bl_first_layer=0.14 --set mesh.sizes.bl_total=1.4
      --set mesh.sizes.solid_layers=2) ;;
    C-1) level=(--set mesh.level=C --set mesh.sizes.core_size=0.99
      --set mesh.sizes.bl_first_layer=0.099 --set mesh.sizes.bl_total=0.99
      --set mesh.sizes.solid_layers=3) ;;
    C) level=(--set mesh.level=C) ;;
    *) echo "unknown level \"$1\" (tiny, mid, C-2, C-1, C)" >&2; exit 2 ;;
  esac
}

for name in $levels; do
  set_level "$name"
  dts_var=DTS_${name//-/_}
  dts=${!dts_var:-$([ "$name" = tiny ] && echo "0.2 0.1 0.05" || echo "0.1 0.05")}
  for dt_ms in $dts; do
    run=$out/${name}${suffix}_dt${dt_ms}
    [ -f "$run/run_complete" ] && continue # a finished run is kept
    dt=$(/usr/bin/python3 -c "print($dt_ms * 1e-3)")
    start=$(date +%s.%N)
    set +e
    "${mpirun[@]}" "$build/bin/anxfsi" run "$here/cases/pressure_wave_C.toml" \
      -o "$run" "${level[@]}" --set time.dt="$dt" \
      --set time.t_end=9e-3 --set coupling.method=iqn_ils \
      --set solid.displacement_degree="$wall" \
      --set 'output.fields=[]' \
      --set checkpoint.interval=0 >"$run.log" 2>&1
    echo $? >"$run.exit"
    set -e
    /usr/bin/python3 -c "print($(date +%s.%N) - $start)" >"$run.wall"
  done
done

/usr/bin/python3 - "$out" "$ranks" "${REFERENCE:-}" <<'EOF'
import csv, glob, os, re, sys
out, ranks, reference = sys.argv[1:]

def peak(rows, column="A_ux"):
    """Largest value of a column and its time, refined by the parabola
    through the three samples around the largest one (the runs' steps
    differ: the sampled maximum alone would carry an O(dt) time error)."""
    t = [float(r["t"]) for r in rows]
    u = [float(r[column]) for r in rows]
    k = max(range(len(u)), key=u.__getitem__)
    if 0 < k < len(u) - 1:
        h = t[k + 1] - t[k]
        a, b, c = u[k - 1], u[k], u[k + 1]
        d = a - 2 * b + c
        if d < 0 and abs(t[k] - t[k - 1] - h) < 1e-12:
            s = 0.5 * (a - c) / d
            return b - 0.25 * (a - c) * s, t[k] + s * h
    return u[k], t[k]

def read(run):
    path = os.path.join(run, "time_series.csv")
    return list(csv.DictReader(open(path))) if os.path.exists(path) else []

def tetrahedra(run):
    """{"fluid": n, "solid": n} from the run's log (RUN.log beside it)."""
    log = run.rstrip("/") + ".log"
    if not os.path.exists(log):
        return {}
    found = re.findall(r"(fluid|solid) mesh: (\d+) tetrahedra", open(log).read())
    return {k: int(n) for k, n in found}

def core_size(run):
    """The mesh's core size h [mm] from the run's log (RUN.log beside it)."""
    log = run.rstrip("/") + ".log"
    found = os.path.exists(log) and re.search(r"core_size_mm = ([0-9.eE+-]+)", open(log).read())
    return float(found.group(1)) if found else None

def cells(run):
    """Fluid and solid tetrahedra from the run's log."""
    found = tetrahedra(run)
    return " + ".join(f"{n/1e3:.1f}k" for n in found.values()) or "-"

def richardson(levels):
    """Limit of a value on three meshes [(h, u)] from coarse to fine, with
    unequal refinement ratios: the order p solves
    (u2 - u1) / (u3 - u2) = (h1^p - h2^p) / (h2^p - h3^p) (bisection on
    0.05 < p < 8), then u_inf = u3 + (u3 - u2) h3^p / (h2^p - h3^p).
    None when the changes are not monotone (not in the asymptotic range)."""
    (h1, u1), (h2, u2), (h3, u3) = levels
    if (u2 - u1) * (u3 - u2) <= 0:
        return None
    q = (u2 - u1) / (u3 - u2)
    f = lambda p: (h1**p - h2**p) / (h2**p - h3**p) - q
    lo, hi = 0.05, 8.0
    if f(lo) * f(hi) > 0:
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(lo) * f(mid) > 0 else (lo, mid)
    p = 0.5 * (lo + hi)
    return p, u3 + (u3 - u2) * h3**p / (h2**p - h3**p)

runs = []
for run in sorted(glob.glob(f"{out}/*_dt*")):
    if not os.path.isdir(run):
        continue
    level, dt = os.path.basename(run).rsplit("_dt", 1)
    rows = read(run)
    code = open(run + ".exit").read().strip() if os.path.exists(run + ".exit") else "?"
    wall = float(open(run + ".wall").read()) if os.path.exists(run + ".wall") else float("nan")
    runs.append(dict(level=level, dt=float(dt), rows=rows, code=code, wall=wall,
                     cells=cells(run)))

if reference:
    ref_rows = read(reference)
    ref_name = f"{os.path.basename(reference.rstrip('/'))} (given)"
else:
    done = [r for r in runs if r["rows"] and r["code"] == "0"]
    order = {"tiny": 0, "mid": 1, "C-2": 1, "C-1": 2, "C": 3}
    best = max(done, key=lambda r: (order.get(r["level"], 0), -r["dt"]))
    ref_rows, ref_name = best["rows"], f"{best['level']}, dt {best['dt']:g} ms (finest here)"
ref_u, ref_t = peak(ref_rows)
if float(ref_rows[-1]["t"]) < ref_t + 1e-3:
    print(f"warning: the reference ends at t = {float(ref_rows[-1]['t'])*1e3:.2f} ms, "
          "within 1 ms of its peak: it may not have reached it")

print(f"pressure wave: peak u_x(A) against run time, {ranks} rank(s); reference "
      f"{ref_name}: peak {ref_u*1e3:.5f} mm at {ref_t*1e3:.3f} ms")
print("| level | tets fluid + solid | dt [ms] | steps | sub-its mean | wall [s] | "
      "s/step | peak u_x(A) [mm] | t_peak [ms] | rel. error peak | error t_peak [ms] | exit |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in runs:
    rows = r["rows"]
    if not rows:
        print(f"| {r['level']} | {r['cells']} | {r['dt']:g} | 0 | - | - | - | - | - | - | - | {r['code']} |")
        continue
    u, t = peak(rows)
    its = [float(x["sub_iterations"]) for x in rows]
    n = len(rows)
    print(f"| {r['level']} | {r['cells']} | {r['dt']:g} | {n} | {sum(its)/n:.1f} | "
          f"{r['wall']:.0f} | {r['wall']/n:.2f} | {u*1e3:.5f} | {t*1e3:.3f} | "
          f"{abs(u-ref_u)/abs(ref_u):.2e} | {abs(t-ref_t)*1e3:.3f} | {r['code']} |")

# Mesh convergence at the reference's time step: tiny, mid and the given
# reference (level C), with h ~ (fluid tetrahedra)^(-1/3) (they are not one
# family), and C-2, C-1 and C, one family scaled in every length (boundary
# layer included), with h its core size: there N grows more slowly than
# h^-3, because the boundary layer is a fixed number of cells thick.
if reference:
    ref_dt = float(ref_rows[1]["t"]) - float(ref_rows[0]["t"])
    n_ref = tetrahedra(reference).get("fluid")
    for coarse, nominal in ((("tiny", "mid"), False), (("C-2", "C-1"), True)):
        size = lambda run, n: core_size(run) if nominal else n ** (-1 / 3)
        sequence = []
        for name in coarse:
            same = [r for r in runs if r["level"] == name and r["rows"] and r["code"] == "0"
                    and abs(r["dt"] * 1e-3 - ref_dt) < 1e-9]
            run = same and f"{out}/{name}_dt{same[0]['dt']:g}"
            n = run and tetrahedra(run).get("fluid")
            if n and size(run, n):
                sequence.append((size(run, n), peak(same[0]["rows"])[0], name, n))
        if len(sequence) < 2 or not n_ref or not size(reference, n_ref):
            print(f"\nRichardson ({', '.join(coarse)}, reference): needs both at dt = "
                  f"{ref_dt*1e3:g} ms and the reference's log (REFERENCE.log, for its "
                  "cell count and core size)")
            continue
        sequence.append((size(reference, n_ref), ref_u, "reference", n_ref))
        fit = richardson([(h, u) for h, u, _, _ in sequence])
        levels = ", ".join(f"{name} ({n} fluid tets) {u*1e3:.5f}" for _, u, name, n in sequence)
        measure = "h = core size" if nominal else "h ~ N^(-1/3)"
        if fit is None:
            print(f"\nRichardson at dt = {ref_dt*1e3:g} ms: {levels} mm: not monotone, "
                  "no limit (not in the asymptotic range)")
        else:
            p, limit = fit
            # Roache's grid convergence index of the finest level (safety
            # factor 1.25 for three levels): its error band.
            (_, u2, _, _), (h3, u3, _, _) = sequence[1:]
            gci = 1.25 * abs((u3 - u2) / u3) / ((sequence[1][0] / h3) ** p - 1)
            print(f"\nRichardson at dt = {ref_dt*1e3:g} ms: {levels} mm; observed order "
                  f"{p:.2f} in {measure}; limit {limit*1e3:.5f} mm; the reference is "
                  f"{100*(ref_u-limit)/limit:+.1f} % from it, GCI {100*gci:.1f} % (the "
                  "time error at this dt is not in it)")
EOF
