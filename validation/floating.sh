#!/usr/bin/env bash
# The paper's floating bodies (barge, breakwaters A and B) alone in still
# water: draught (or buoyancy) at rest and natural periods against the
# hydrostatic estimates, modified and unmodified force side by side
# (`sph-cli validate --suite floating`); the report goes into
# docs/validation.md.
# Usage: validation/floating.sh [quick|full]
set -euo pipefail
cd "$(dirname "$0")/.."
tier="${1:-quick}"
out="runs/validation-floating-$tier"
status=0
cargo run --release -q -p sph-cli -- validate --tier "$tier" --suite floating --out "$out" || status=$?
test -f "$out/report.md" || exit "$status"
mkdir -p "docs/validation/floating-$tier"
cp "$out"/*.svg "docs/validation/floating-$tier/"
body="$(mktemp)"
tail -n +3 "$out/report.md" | sed -E "s#\]\(([a-z0-9_-]+\.svg)\)#](validation/floating-$tier/\1)#g" > "$body"
validation/write-section "floating-$tier" "$tier" "validation/floating.sh $tier" "$body"
rm -f "$body"
exit "$status"
