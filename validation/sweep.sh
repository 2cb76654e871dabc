#!/usr/bin/env bash
# The bundled response sweeps (`sph-cli sweep`, docs/cases.md "Sweeps"), run
# and published into docs/validation.md with their plots.
# Usage: validation/sweep.sh NAME [quick|full] [SWEEP ARGS...]
#   NAME   barge-roll          the barge's roll, 9 periods 0.8–2.0 s
#          breakwater-b-heave  breakwater B's heave, 8 periods 0.8–1.8 s
#          round-bilge-moored  the moored round-bilge hull's sway, heave and
#                              roll, 8 periods 0.6–1.6 s about its heave
#                              (0.63 s dry) and roll (0.81 s dry) resonances
#   TIER   quick: a coarse spacing, an hour or two on 2 cores;
#          full: at least 8 particles per wave height and 10 per draught
#          (issue 41), days on 2 cores (docs/performance.md)
# Extra arguments go to `sph-cli sweep` (for example --jobs 2, or --emit
# slurm to run the sweep on a cluster and `sph-cli sweep --collect DIR`
# after it).
set -euo pipefail
cd "$(dirname "$0")/.."
name="${1:?usage: validation/sweep.sh NAME [quick|full] [SWEEP ARGS...]}"
tier="${2:-quick}"
shift $(($# < 2 ? $# : 2))
laws=(--law pressure,modified-relative)
case "$name" in
  barge-roll)
    # H = 0.06 m, draught 0.05 m: 10 per draught at 0.005 m.
    dx=$([ "$tier" = full ] && echo 0.005 || echo 0.0166667)
    height=0.06 draught=0.05
    args=(barge --periods 0.8,0.9,1.0,1.1,1.2,1.4,1.6,1.8,2.0
          --potential-flow validation/potential-flow/barge.csv) ;;
  breakwater-b-heave)
    # H = 0.055 m, draught 0.084 m: 8 per height at 0.006 m (the paper's).
    dx=$([ "$tier" = full ] && echo 0.006 || echo 0.02)
    height=0.055 draught=0.084
    args=(breakwater-b --periods 0.8,0.9,1.0,1.1,1.2,1.4,1.6,1.8
          --potential-flow validation/potential-flow/breakwater-b.csv) ;;
  round-bilge-moored)
    # H = 0.06 m, draught 0.1 m: 8 per height at 0.0075 m. No potential-flow
    # section for the rounded hull exists in validation/potential_flow.py.
    dx=$([ "$tier" = full ] && echo 0.0075 || echo 0.02)
    height=0.06 draught=0.1
    args=(round-bilge-moored --periods 0.6,0.7,0.8,0.9,1.0,1.2,1.4,1.6) ;;
  *) echo "unknown sweep '$name'; see the usage at the top of $0" >&2; exit 2 ;;
esac
if [ "$tier" = quick ]; then laws=(--law pressure); fi
out="runs/sweep-$name-$tier"
command="validation/sweep.sh $name $tier${*:+ $*}"
status=0
cargo run --release -q -p sph-cli -- sweep "${args[@]}" "${laws[@]}" --dx "$dx" --out "$out" "$@" \
  || status=$?
test -f "$out/report.md" || exit "$status"
plots="sweep-$name-$tier"
mkdir -p "docs/validation/$plots"
cp "$out"/*.svg "docs/validation/$plots/"
body="$(mktemp)"
resolution=$(awk -v h="$height" -v d="$draught" -v dx="$dx" \
  'BEGIN { printf "dx = %s m: %.1f particles per wave height and %.1f per draught", dx, h/dx, d/dx }')
if [ "$tier" = quick ]; then
  echo "Quick tier, $resolution (issue 41 asks for 8 and 10: the full tier). A coarse curve, for its shape." > "$body"
else
  echo "Full tier, $resolution." > "$body"
fi
echo >> "$body"
sed -E "s#\]\(([A-Za-z0-9_-]+\.svg)\)#](validation/$plots/\1)#g" "$out/report.md" >> "$body"
validation/write-section "sweep-$name-$tier" "$tier" "$command" "$body"
rm -f "$body"
exit "$status"
