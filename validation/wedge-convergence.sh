#!/usr/bin/env bash
# The wedge entry on a grid of sound speeds and particle spacings
# (`sph-cli validate --suite wedge-convergence`): how far the slam has
# converged, and how much the water compresses at each c0. The report goes
# into docs/validation.md.
# Usage: validation/wedge-convergence.sh [quick|full]
#   quick: dx = 0.01 and 0.004 m, c0 = 40, 80, 160 (8 runs, minutes)
#   full:  adds dx = 0.002 m, the paper's (12 runs, about 20 minutes on 2 cores)
set -euo pipefail
tier="${1:-quick}"
exec "$(dirname "$0")/publish" "wedge-convergence-$tier" "wedge-convergence-$tier" \
  "validation/wedge-convergence.sh $tier" "$tier" "runs/validation-wedge-convergence-$tier" \
  --suite wedge-convergence
