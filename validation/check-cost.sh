#!/usr/bin/env bash
# `sph-cli check`'s cost estimate against the wall time of the same run, as
# a Markdown table for docs/performance.md ("`sph-cli check`'s cost against
# real runs"). Each row is one `check` and one `run --quiet` of the same
# case and overrides, one after the other on an otherwise idle machine: a
# second process on the cores slows the run and not the estimate, so run
# nothing beside it.
# Usage: validation/check-cost.sh [quick|full]
#   quick: nine small runs of six cases (about 2 minutes on 2 cores)
#   full:  adds the wedge at the paper's dx = 0.002 m to the end of its slam
#          (t = 32.4 ms; about 10 minutes more)
set -euo pipefail
tier="${1:-quick}"
case "$tier" in quick | full) ;; *) echo "usage: $0 [quick|full]" >&2; exit 2 ;; esac
cd "$(dirname "$0")/.."
cargo build --release -q -p sph-cli
bin=target/release/sph-cli
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

rows=(
  "dambreak --dx 0.02 --t-end 0.4"
  "dambreak --dx 0.01 --t-end 0.2"
  "dambreak --dx 0.0125 --t-end 0.5"
  "wedge --dx 0.005"
  "cavity --dx 0.02 --t-end 2"
  "flume --dx 0.03 --t-end 3"
  "breakwater-b --dx 0.03 --t-end 3"
  "barge --dx 0.03 --t-end 2"
  "round-bilge --dx 0.025 --t-end 2"
)
if [ "$tier" = full ]; then
  rows+=("wedge --t-end 0.032441")
fi

echo "| case | check | run | check / run |"
echo "|---|---|---|---|"
worst=1
for row in "${rows[@]}"; do
  # shellcheck disable=SC2086 # the row is a list of arguments
  estimate=$("$bin" check $row | awk '
    /^steps/ { steps = $3 }
    /^cost/ { for (i = 1; i <= NF; i++) if ($i == "a" && $(i + 1) == "step,") per = $(i - 2); sub(/^\(/, "", per) }
    END { printf "%.3f", steps * per }')
  # shellcheck disable=SC2086
  "$bin" run $row --out "$out/run" --overwrite --quiet > /dev/null
  wall=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["wall_seconds"])' "$out/run/summary.json")
  ratio=$(python3 -c "print(f'{$estimate / $wall:.2f}')")
  python3 -c "
def d(s):
    return f'{s:.1f} s' if s < 60 else f'{int(s // 60)} min {s % 60:.0f} s'
print(f'| \`$row\` | {d($estimate)} | {d($wall)} | $ratio |')"
  worst=$(python3 -c "r = $ratio; w = $worst; print(r if abs(r - 1) > abs(w - 1) else w)")
done
echo
echo "Farthest from 1: $worst (the goal is within 30%, 0.7 to 1.3)."
