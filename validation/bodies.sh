#!/usr/bin/env bash
# Walls and bodies (sph-bodies): the dam break against Martin & Moyce (1952) with both force
# laws, and with both pair loops at the finest resolution. Writes its section of
# docs/validation.md.
# Usage: validation/bodies.sh [quick|full]
set -euo pipefail
cd "$(dirname "$0")/.."
tier="${1:-quick}"
cargo build --release -q -p sph-bodies --example bodies_validation
bin=target/release/examples/bodies_validation
if [ "$tier" = full ]; then resolutions=(20 40); else resolutions=(20); fi
# Each pair once falls back to the gather below about a thousand particles
# (a/dx = 20 has 800), so it is run at the finest resolution only.
finest="${resolutions[-1]}"
[ "$finest" -gt 20 ] || finest=

out=$(mktemp)
{
  echo "### Dam break against Martin & Moyce (1952), n² = 2 (sph-bodies)"
  echo
  echo "Column a = 0.1 m wide, 2a high, tank 5.5a long with Monaghan–Kajtar walls (β = 2, α = g·2a),"
  echo "c0 = 10·√(2g·2a), cubic spline, Lo–Shao, Shepard every 20 steps, RK4. Front Z = x/a (leading"
  echo "particle + dx/2, from the wall as the fluid sees it) against the digitised data at each T."
  echo "The pair loop is the gather, or each pair once (\`fluid.pair_loop\`, as \`cases/dambreak.ron\`)."
  echo
  echo "| a/dx | force law | pair loop | T = 0.83 | T = 1.22 | T = 2.00 | T = 2.55 | T = 3.35 | mean abs | steps | wall s |"
  echo "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
  for r in "${resolutions[@]}"; do
    for law in unmodified modified; do $bin dam-break "$r" "$law" gather; done
  done
  if [ -n "$finest" ]; then
    for law in unmodified modified; do $bin dam-break "$finest" "$law" each-pair-once; done
  fi
} > "$out"
cat "$out"
validation/write-section "bodies-$tier" "$tier" "validation/bodies.sh $tier" "$out"
rm -f "$out"
