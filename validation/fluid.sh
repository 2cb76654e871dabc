#!/usr/bin/env bash
# Fluid validation (sph-fluid): Taylor–Green decay rate and the elliptical drop at
# several resolutions. Writes its section of docs/validation.md.
# Usage: validation/fluid.sh [quick|full]
set -euo pipefail
cd "$(dirname "$0")/.."
tier="${1:-quick}"
cargo build --release -q -p sph-fluid --example fluid_validation
bin=target/release/examples/fluid_validation

if [ "$tier" = full ]; then
  tg_cases=("50 0" "50 25" "50 40" "100 0" "100 25" "100 40")
  drop_cases=("0.04 1.33" "0.02 1.33" "0.04 1.6" "0.02 1.6" "0.01 1.6")
else
  tg_cases=("50 0" "50 40")
  drop_cases=("0.04 1.33" "0.04 1.6")
fi

out=$(mktemp)
{
  echo "### Taylor–Green vortex, Re = 100 (sph-fluid)"
  echo
  echo "Periodic unit box, U = 1, ν = 0.01, ρ0 = 1, c0 = 10, h = 1.33 dx, cubic spline, Lo–Shao, Shepard every"
  echo "20 steps, artificial pressure on, RK4. Decay rate of the kinetic energy fitted to ln KE(t) on"
  echo "[0, 1] against the exact 16π²ν."
  echo
  echo "| particles | shifting | measured rate | exact | error | steps | wall s |"
  echo "|---|---|---:|---:|---:|---:|---:|"
  for c in "${tg_cases[@]}"; do $bin taylor-green $c; done
  echo
  echo "### Elliptical drop (Monaghan 1994) at t = 8 ms (sph-fluid)"
  echo
  echo "R = 1 m, A0 = 100 1/s, c0 = 1400 m/s, no gravity. Semi-axes from the particles' second moments,"
  echo "normalised by their initial values, against the exact ODE solution."
  echo
  echo "| dx (m) | h/dx | particles | error a | error b | steps | wall s |"
  echo "|---|---|---:|---:|---:|---:|---:|"
  for c in "${drop_cases[@]}"; do $bin drop $c; done
} > "$out"
cat "$out"
validation/write-section "fluid-$tier" "$tier" "validation/fluid.sh $tier" "$out"
rm -f "$out"
