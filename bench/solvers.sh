#!/usr/bin/env bash
# The solver benchmark of README "Solver performance" (issue 6), in one go: every ladder with the
# installed `ozomapf`, 30 s per instance, each instance in its own child process (peak memory is
# its RSS). Not part of CI. Needs the MovingAI maps (default: ../shared/benchmarks/movingai beside
# the checkout; or MOVINGAI=DIR) and, for the comparison, `pip install pymapf==0.9.0`.
#
#   bench/solvers.sh [OUT_DIR]        # CSVs and logs into OUT_DIR (default bench/results/)
#
# Runs, in order (about 30 minutes on 2 cores):
#   1. standard, optimal: every map, agents 10:100:10 (a ladder stops after two failures), with
#      pymapf's CBS on the same instances in the same run (its ladder stops after its own two)
#   2. the state-of-the-art rungs of issue 6: random-32-32-20 k=50,55,60; empty-16-16 k=40;
#      empty-8-8 k=28,32
#   3. m2u, optimal: empty-8-8, random-32-32-20, empty-16-16, agents 10:100:10
#   4. W = 1.2, both semantics: random-32-32-20, agents 50:200:25
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
data="${MOVINGAI:-$here/../shared/benchmarks/movingai}"
mkdir -p "${1:-$here/bench/results}"
out="$(cd "${1:-$here/bench/results}" && pwd)"
cd "$data"
run() {
  local name=$1
  shift
  echo "== $name: ozomapf bench $*" | tee "$out/$name.log" >&2
  ozomapf bench "$@" --csv "$out/$name.csv" | tee -a "$out/$name.log"
}
compare=()
if python -c "import pymapf" 2>/dev/null; then
  compare=(--compare pymapf)
else
  echo "bench: pymapf is not installed (pip install pymapf==0.9.0): comparison skipped" >&2
fi
run standard maps/*.map --scen-dir scen-even --agents 10:100:10 --time-limit 30 "${compare[@]}"
run sota-random maps/random-32-32-20.map --scen-dir scen-even --agents 50,55,60 --time-limit 30
run sota-empty16 maps/empty-16-16.map --scen-dir scen-even --agents 40 --time-limit 30
run sota-empty8 maps/empty-8-8.map --scen-dir scen-even --agents 28,32 --time-limit 30
run m2u maps/empty-8-8.map maps/random-32-32-20.map maps/empty-16-16.map --scen-dir scen-even \
  --agents 10:100:10 --time-limit 30 --semantics m2u
run w12-standard maps/random-32-32-20.map --scen-dir scen-even --agents 50:200:25 --time-limit 30 \
  --suboptimality 1.2
run w12-m2u maps/random-32-32-20.map --scen-dir scen-even --agents 50:200:25 --time-limit 30 \
  --suboptimality 1.2 --semantics m2u
echo "bench: results in $out/" >&2
