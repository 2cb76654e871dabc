#!/usr/bin/env bash
# The paper's floating bodies (barge, breakwaters A and B) and the
# round-bilge hull alone in still
# water: draught (or buoyancy) at rest and natural periods against the
# hydrostatic estimates, every force law side by side
# (`sph-cli validate --suite floating`); the report goes into
# docs/validation.md.
# Usage: validation/floating.sh [quick|full] [CASE...] [--law LAW...]
#   CASE  barge, breakwater-a, breakwater-b or round-bilge: only these, in their own
#         section (floating-TIER-CASE).
#   LAW   modified-as-printed, modified-relative, unmodified or pressure.
set -euo pipefail
exec "$(dirname "$0")/publish-cases" floating "${1:-quick}" "${@:2}"
