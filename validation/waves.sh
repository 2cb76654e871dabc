#!/usr/bin/env bash
# The empty wave flume (cases/flume.ron, d = 0.9 m, T = 1.2 s, H = 0.06 m):
# wave height along the flume, wavelength from the phase lag, the sponge's
# reflection coefficient (Goda & Suzuki) with and without the sponge, and the
# mean water level (`sph-cli validate --suite waves`); the report goes into
# docs/validation.md.
# Usage: validation/waves.sh [quick|full]
set -euo pipefail
tier="${1:-quick}"
exec "$(dirname "$0")/publish" "waves-$tier" "waves-$tier" "validation/waves.sh $tier" \
  "$tier" "runs/validation-waves-$tier" --suite waves
