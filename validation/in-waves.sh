#!/usr/bin/env bash
# The paper's floating bodies in regular waves (Sections 4.3–4.4): the barge's
# roll and the breakwaters' heave against the incident wave at the body,
# reflection (Goda & Suzuki) and transmission, hull pressures, modified and
# unmodified force side by side, and the same flumes without the bodies
# (`sph-cli validate --suite in-waves`); the report goes into
# docs/validation.md.
# Usage: validation/in-waves.sh [quick|full] [CASE...] [--law LAW...]
#   CASE  barge, breakwater-a, breakwater-b or round-bilge: only these, in their own
#         section (in-waves-TIER-CASE); the full tier takes hours a case.
#   LAW   modified-as-printed, modified-relative, unmodified or pressure.
set -euo pipefail
exec "$(dirname "$0")/publish-cases" in-waves "${1:-quick}" "${@:2}"
