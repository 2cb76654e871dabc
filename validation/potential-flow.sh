#!/usr/bin/env bash
# Linear potential-flow reference for the floating bodies in waves: the
# barge's roll and the breakwaters' heave response (RAO, phase), added
# inertia, radiation damping and natural periods of the cases' 2D sections,
# from Capytaine (validation/potential_flow.py). Installs Capytaine into a
# virtual environment under runs/ (needs Python 3 and the package index) and
# writes the table into docs/validation.md.
# Usage: validation/potential-flow.sh [quick|full]
set -euo pipefail
cd "$(dirname "$0")/.."
tier="${1:-quick}"
venv=runs/.venv-capytaine
if ! "$venv/bin/python" -c "import capytaine" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q "capytaine==3.0.0"
fi
body="$(mktemp)"
OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}" "$venv/bin/python" -W ignore validation/potential_flow.py "$tier" > "$body"
validation/write-section "potential-flow-$tier" "$tier" "validation/potential-flow.sh $tier" "$body"
rm -f "$body"
