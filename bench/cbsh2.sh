#!/usr/bin/env bash
# The CBSH2-RTC comparison of issue 15 (not part of CI): ozomapf's CBS (the `bench_movingai`
# example, release build, its default CG heuristic and reasoning) and CBSH2-RTC (Li et al. 2021,
# built by you outside this repository from its public source; nothing here fetches or builds
# it) on the same MovingAI instances (the first K agents of `*-even-1.scen`), side by side in one
# run: for each instance CBSH2-RTC first, then ozomapf, each in its own process with the same time
# limit. Prints one tab-separated row per instance: map, k, CBSH2-RTC's outcome, sum of costs,
# time (its own `runtime`, which leaves out its preprocessing), high-level nodes expanded and root
# f (g + h), then ozomapf's solved, time (whole solve, distances included), nodes expanded, sum of
# costs, root f, and ozomapf's time over CBSH2-RTC's. Every ozomapf plan is checked by the core
# validator. A ladder of a map stops after two rungs that neither solver solves.
#
#   CBSH2=/path/to/CBSH2-RTC/build/cbs bench/cbsh2.sh [TIME_LIMIT_S] [MAP:K1,K2,.. ...]
#   default: 30 s; den312d:10,20,30,40,50,60 lak303d:10,20,30,40,50
#            warehouse-10-20-10-2-1:50,60,70,80,90,100
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
data="${MOVINGAI:-$here/../shared/benchmarks/movingai}"
cbsh2="${CBSH2:?set CBSH2 to the CBSH2-RTC binary (its build/cbs)}"
limit="${1:-30}"
shift || true
ladders=("$@")
if [[ ${#ladders[@]} -eq 0 ]]; then
  ladders=(den312d:10,20,30,40,50,60 lak303d:10,20,30,40,50 warehouse-10-20-10-2-1:50,60,70,80,90,100)
fi
cd "$here"
cargo build --quiet --release -j 2 -p ozomapf-solve --example bench_movingai
bench="${CARGO_TARGET_DIR:-$here/target}/release/examples/bench_movingai"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
printf 'map\tk\tcbsh2\tcbsh2_cost\tcbsh2_s\tcbsh2_nodes\tcbsh2_root_f\tozomapf\tozomapf_s\tozomapf_nodes\tozomapf_cost\tozomapf_root_f\tratio\n'
for ladder in "${ladders[@]}"; do
  map="${ladder%%:*}"
  failures=0
  ks="${ladder#*:}"
  for kk in ${ks//,/ }; do
    map_file="$data/maps/$map.map"
    scen="$data/scen-even/$map-even-1.scen"
    # CBSH2-RTC prints "<outcome>,<cost>,<runtime>,<HL expanded>,<LL expanded>,<min f>,<root g>,<root f>,".
    line="$("$cbsh2" -m "$map_file" -a "$scen" -k "$kk" -t "$limit" -o "$tmp/cbsh2.csv" 2>&1 | tail -1)"
    IFS=, read -r outcome c_cost c_s c_nodes _ _ _ c_root <<<"${line##*: }"
    # bench_movingai: map k semantics solved time_s expanded generated ll_expanded cost lb root_lb ...
    row="$("$bench" "$map_file" "$scen" "$kk" --time-limit "$limit" | tail -1)"
    IFS=$'\t' read -r _ _ _ o_solved o_s o_nodes _ _ o_cost _ o_root _ <<<"$row"
    ratio="$(awk -v a="$o_s" -v b="$c_s" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')"
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$map" "$kk" "$outcome" "$c_cost" "$c_s" \
      "$c_nodes" "$c_root" "$o_solved" "$o_s" "$o_nodes" "$o_cost" "$o_root" "$ratio"
    if [[ "$outcome" != Optimal && "$o_solved" != yes ]]; then
      failures=$((failures + 1))
      [[ $failures -ge 2 ]] && break
    fi
  done
done
