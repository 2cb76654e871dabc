#!/usr/bin/env bash
# The wedge entry at several CFL numbers, for each force law, with and
# without the paper's Shepard filter: how much the results depend on the
# time step, and why (`sph-cli validate --suite time-step`). The report goes
# into docs/validation.md.
# Usage: validation/time-step.sh [quick|full]
#   quick: dx = 0.01 m, CFL 0.1, 0.25, 0.4, filter on and off (18 runs, minutes)
#   full:  dx = 0.004 m, CFL 0.1 and 0.25, filter on (6 runs, about 15 minutes)
set -euo pipefail
tier="${1:-quick}"
exec "$(dirname "$0")/publish" "time-step-$tier" "time-step-$tier" "validation/time-step.sh $tier" \
  "$tier" "runs/validation-time-step-$tier" --suite time-step
