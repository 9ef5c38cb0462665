#!/usr/bin/env bash
# The main job: install what is missing, build, and plan a PDDLGym Blocksworld problem with all
# three services in one process (the embedded default: built-in PDDL world, oracle grounder).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
# Only the CLI (and what it links): no tests, no benches.
"$root/scripts/build.sh" --target symbolizer_cli
shared="$root/../shared/data/pddlgym"
exec "${BUILD_DIR:-$root/build}/client/symbolizer" plan \
  --domain "$shared/blocks.pddl" --problem "$shared/blocks/problem1.pddl" "$@"
