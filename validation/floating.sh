#!/usr/bin/env bash
# The paper's floating bodies (barge, breakwaters A and B) alone in still
# water: draught (or buoyancy) at rest and natural periods against the
# hydrostatic estimates, modified and unmodified force side by side
# (`sph-cli validate --suite floating`); the report goes into
# docs/validation.md.
# Usage: validation/floating.sh [quick|full]
set -euo pipefail
tier="${1:-quick}"
exec "$(dirname "$0")/publish" "floating-$tier" "floating-$tier" "validation/floating.sh $tier" \
  "$tier" "runs/validation-floating-$tier" --suite floating
