#!/usr/bin/env bash
# The LaCAM benchmark of issue 15 (not part of CI): `--solver lacam` on the ten MovingAI
# `*-even-1.scen` scenarios at their full agent count (32 to 1,040 agents), 10 s each, one after
# another in one process; prints per map the time to the first plan, its sum of costs, the sum
# of costs at the time limit and the lower bound. Every plan is checked by the core validator.
#
# With LACAM3=/path/to/lacam3/build/main (Okumura's lacam3, built by you outside this repository;
# nothing here fetches or builds it) each instance also runs through lacam3 with the same time
# limit in the same run, and its plan is validated and costed the same way.
#
#   bench/lacam.sh [TIME_LIMIT_S] [MAP_NAME ...]    # default 10 s, all ten maps
#   MOVINGAI=DIR SEMANTICS=m2u bench/lacam.sh 10    # other data, move-to-unoccupied (no lacam3)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
data="${MOVINGAI:-$here/../shared/benchmarks/movingai}"
limit="${1:-10}"
shift || true
args=(--dir "$data" --time-limit "$limit" --semantics "${SEMANTICS:-standard}")
if [[ -n "${LACAM3:-}" ]]; then
  args+=(--lacam3 "$LACAM3")
fi
cd "$here"
cargo run --quiet --release -j 2 -p ozomapf-solve --example bench_lacam -- "${args[@]}" "$@"
