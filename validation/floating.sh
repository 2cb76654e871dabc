#!/usr/bin/env bash
# The paper's floating bodies (barge, breakwaters A and B) alone in still
# water: draught (or buoyancy) at rest and natural periods against the
# hydrostatic estimates, modified and unmodified force side by side
# (`sph-cli validate --suite floating`); the report goes into
# docs/validation.md.
# Usage: validation/floating.sh [quick|full] [CASE...]
#   CASE  barge, breakwater-a or breakwater-b: only these, in their own
#         section (floating-TIER-CASE).
set -euo pipefail
exec "$(dirname "$0")/publish-cases" floating "${1:-quick}" "${@:2}"
