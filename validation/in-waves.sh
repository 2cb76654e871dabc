#!/usr/bin/env bash
# The paper's floating bodies in regular waves (Sections 4.3–4.4): the barge's
# roll and the breakwaters' heave against the incident wave at the body,
# reflection (Goda & Suzuki) and transmission, hull pressures, modified and
# unmodified force side by side, and the same flumes without the bodies
# (`sph-cli validate --suite in-waves`); the report goes into
# docs/validation.md.
# Usage: validation/in-waves.sh [quick|full]
set -euo pipefail
tier="${1:-quick}"
exec "$(dirname "$0")/publish" "in-waves-$tier" "in-waves-$tier" "validation/in-waves.sh $tier" \
  "$tier" "runs/validation-in-waves-$tier" --suite in-waves
