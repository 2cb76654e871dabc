#!/usr/bin/env bash
# The wedge water entry with the symplectic integrator (`fluid.integrator:
# Symplectic`, not the paper's), against the same momentum theory and Wagner
# peak as the RK4 figures of validation/cases.sh, to set beside them.
# `sph-cli validate`'s report goes into docs/validation.md.
# Usage: validation/integrator.sh [quick|full]
set -euo pipefail
tier="${1:-quick}"
exec "$(dirname "$0")/publish" "integrator-$tier" "integrator-$tier" "validation/integrator.sh $tier" \
  "$tier" "runs/validation-integrator-$tier" --suite wedge --set fluid.integrator=Symplectic
