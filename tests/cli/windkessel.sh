#!/usr/bin/env bash
# The Windkessel (RCR) outlet from a case file, end to end:
#   windkessel.sh ANXFSI SOURCE_DIR WORK_DIR rigid|fsi
#   rigid  the tiny R mesh (velocity inlet, BDF2): 3 steps, then
#          --restart latest to 6;
#   fsi    the tiny pressure-wave tube (pressure inlet, BDF1, coupled): 4
#          steps.
# Each step's P_out in time_series.csv must be the 0D recursion
# C (b0 P_c + b1 P_c^n + b2 P_c^n-1) = Q_out - (P_c - P_d)/R_d,
# P = P_c + R_p Q_out driven by the CSV's own Q_out (BDF1 first, the
# case's order after), across the restart too.
set -euo pipefail
cli=$1 src=$2 work=$3 test=$4
rm -rf "$work/$test" && mkdir -p "$work/$test" && cd "$work/$test"
r_p=1e8 c=2.5e-11 r_d=2e9 p_d=100.0 p_c0=300.0
# One table-valued override: it replaces the case's outlet table, whose
# resistance (or pressure) keys a Windkessel does not take.
windkessel=(--set "boundary.outlet={type=\"windkessel\", \
proximal_resistance=$r_p, capacitance=$c, distal_resistance=$r_d, \
distal_pressure=$p_d, initial_pressure=$p_c0, p0_ramp_time=0.0}")
case $test in
rigid)
  order=2
  tiny=("$src/cases/R2_rigid.toml" --set mesh.sizes.core_size=1.0
    --set mesh.sizes.bl_first_layer=0.1 --set mesh.sizes.bl_total=0.2
    --set mesh.sizes.solid_layers=1 --set checkpoint.interval=1
    --set fluid.bdf_order=2 "${windkessel[@]}")
  "$cli" run "${tiny[@]}" --set time.t_end=0.015 -o run
  "$cli" run "${tiny[@]}" --set time.t_end=0.03 -o run --restart latest
  ;;
fsi)
  order=1
  "$cli" run "$src/cases/pressure_wave_C.toml" --set mesh.level=tiny \
    --set fluid.bdf_order=1 --set time.t_end=2e-4 "${windkessel[@]}" -o run
  ;;
*)
  echo "windkessel.sh: unknown test $test" >&2
  exit 2
  ;;
esac
grep -Eq "type = [\"']windkessel" run/effective_case.toml

/usr/bin/python3 - run/time_series.csv "$order" "$r_p" "$c" "$r_d" "$p_d" \
  "$p_c0" <<'EOF'
import csv, sys
path, order = sys.argv[1], int(sys.argv[2])
r_p, c, r_d, p_d, p_c0 = map(float, sys.argv[3:8])
rows = list(csv.DictReader(open(path)))
pc_n = pc_nm1 = p_c0
t_prev, worst, scale = 0.0, 0.0, 0.0
for n, row in enumerate(rows):
    t, q, p = float(row["t"]), float(row["Q_out"]), float(row["P_out"])
    dt = t - t_prev
    if n == 0 or order == 1:
        b0, history = 1 / dt, -pc_n / dt
    else:
        b0, history = 1.5 / dt, (-2 * pc_n + 0.5 * pc_nm1) / dt
    pc = (q + p_d / r_d - c * history) / (c * b0 + 1 / r_d)
    law = pc + r_p * q
    scale = max(scale, abs(law))
    worst = max(worst, abs(p - law))
    print(f"t = {t:.6g} s  Q_out = {q:.6e}  P_out = {p:.8g} Pa  "
          f"0D recursion {law:.8g} Pa  P_c {pc:.8g} Pa")
    pc_nm1, pc_n, t_prev = pc_n, pc, t
print(f"{len(rows)} steps: max |P_out - recursion| = {worst:.3e} Pa "
      f"({worst / scale:.1e} of max |P|)")
# The CSV holds 10 significant digits.
sys.exit(0 if len(rows) >= 4 and worst <= 1e-7 * scale else 1)
EOF
