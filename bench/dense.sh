#!/usr/bin/env bash
# The small dense benchmark of issue 15 (not part of CI): the dense family
# (crates/ozomapf-solve/src/generate/dense.rs, 4x3 to 8x8 tiles with blocked tiles and walls that
# leave corridors and rings, 3 agents up to a third of the free tiles), both semantics, through
# MDD-SAT (--solver sat, core-guided) and CBS alone, one after the other in one process with the
# same time limit (SOLVERS picks from sat, sat-bottom-up, cbs, auto). Every plan is checked and
# costed by the core validator; where both solve, the costs must be equal (both are optimal). Prints one summary row per semantics and solver: solved, median
# and largest time of the solved, median over all (an unsolved one counted at the limit).
#
#   bench/dense.sh [TIME_LIMIT_S] [COUNT] [SEED]     # default 10 s, 200 instances, seed 1
#   SOLVERS=sat bench/dense.sh 10                    # SAT alone; ROWS=1 prints every instance
#   SOLVERS=auto,cbs ROWS=1 bench/dense.sh 10        # the README's table (an unsolved row: >=BOUND)
#
# The instances as files: cargo run --release -p ozomapf-solve --example gen_dense -- -o DIR
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
limit="${1:-10}"
count="${2:-200}"
seed="${3:-1}"
args=(--time-limit "$limit" --count "$count" --seed "$seed" --solvers "${SOLVERS:-sat,cbs}")
if [[ -n "${ROWS:-}" ]]; then
  args+=(--rows)
fi
cd "$here"
cargo run --quiet --release -j 2 -p ozomapf-solve --example bench_dense -- "${args[@]}"
