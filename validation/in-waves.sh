#!/usr/bin/env bash
# The paper's floating bodies in regular waves (Sections 4.3–4.4): the barge's
# roll and the breakwaters' heave against the incident wave at the body,
# reflection (Goda & Suzuki) and transmission, hull pressures, modified and
# unmodified force side by side, and the same flumes without the bodies
# (`sph-cli validate --suite in-waves`); the report goes into
# docs/validation.md.
# Usage: validation/in-waves.sh [quick|full] [CASE...]
#   CASE  barge, breakwater-a or breakwater-b: only these, published as their
#         own section (in-waves-TIER-CASE), so the full tier (hours a case)
#         can be run one case at a time. Default: all three in one section.
set -euo pipefail
tier="${1:-quick}"
shift || true
section="in-waves-$tier"
only=()
for c in "$@"; do
  section="$section-$c"
  only+=(--only "$c")
done
exec "$(dirname "$0")/publish" "$section" "in-waves-$tier" "validation/in-waves.sh $tier${*:+ $*}" \
  "$tier" "runs/validation-in-waves-$tier" --suite in-waves "${only[@]}"
