#!/usr/bin/env bash
# The paper's cavity and wedge cases against Ghia (1982) and wedge-entry
# momentum theory: `sph-cli validate`, whose report (tables, checks, SVG
# plots) goes into docs/validation.md with its plots in docs/validation/.
# Usage: validation/cases.sh [quick|full]
set -euo pipefail
cd "$(dirname "$0")/.."
tier="${1:-quick}"
out="runs/validation-$tier"
status=0
cargo run --release -q -p sph-cli -- validate --tier "$tier" --suite cavity --suite wedge --out "$out" || status=$?
test -f "$out/report.md" || exit "$status"
mkdir -p "docs/validation/$tier"
cp "$out"/*.svg "docs/validation/$tier/"
body="$(mktemp)"
# The report's own first line names the command; write-section adds it too.
tail -n +3 "$out/report.md" | sed -E "s#\]\(([a-z0-9_]+\.svg)\)#](validation/$tier/\1)#g" > "$body"
validation/write-section "cases-$tier" "$tier" "validation/cases.sh $tier" "$body"
rm -f "$body"
# A failed check still writes its report, then fails the suite.
exit "$status"
