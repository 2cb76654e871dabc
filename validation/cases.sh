#!/usr/bin/env bash
# The paper's cavity and wedge cases against Ghia (1982) and wedge-entry
# momentum theory: `sph-cli validate`, whose report (tables, checks, SVG
# plots) goes into docs/validation.md with its plots in docs/validation/.
# Usage: validation/cases.sh [quick|full] [VALIDATE ARGS...]
#   for example `validation/cases.sh full --reuse-only`: the report from the
#   runs completed so far, running nothing
set -euo pipefail
tier="${1:-quick}"
shift || true
exec "$(dirname "$0")/publish" "cases-$tier" "$tier" "validation/cases.sh $tier${*:+ $*}" \
  "$tier" "runs/validation-$tier" --suite cavity --suite wedge "$@"
