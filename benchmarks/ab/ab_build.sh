#!/bin/bash
# The A/B of two builds of the engine in one run: benchmarks/ab/ab_step.cpp compiled against a git revision
# (A, default HEAD) and against the working tree (B) with the package's flags, then run interleaved,
# REPEATS times each, on the same configurations.  Prints each run, the medians and B/A.  The machines here
# are shared and noisy: quote the ratio of medians of interleaved runs, never one run.
#   bash benchmarks/ab/ab_build.sh [REV] [REPEATS]
# Configurations (CASES, one per line: N phi mu_s kn control warmup steps) may be overridden by the
# environment variable CASES.
set -euo pipefail
cd "$(dirname "$0")/../.."
rev=${1:-HEAD}
repeats=${2:-5}
cases=${CASES:-"1000 0.55 0 1e4 rate 10 60
500 0.54 1 1e6 rate 200 300
500 0.54 1 1e6 stress 200 300"}
flags="-std=gnu++17 -O3 -march=native -fno-math-errno -fopenmp"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
git archive "$rev" | tar -x -C "$work"
c++ $flags -I"$work/src" -I"$work/include" benchmarks/ab/ab_step.cpp -o "$work/ab_A"
c++ $flags -Isrc -Iinclude benchmarks/ab/ab_step.cpp -o "$work/ab_B"
echo "A = $rev ($(git rev-parse --short "$rev")), B = the working tree; $repeats interleaved repeats"
while read -r line; do
  [ -z "$line" ] && continue
  ta=(); tb=()
  for r in $(seq "$repeats"); do
    a=$("$work/ab_A" $line); b=$("$work/ab_B" $line)
    echo "  [$line] A: $a"
    echo "  [$line] B: $b"
    ta+=("${a%% ms*}"); tb+=("${b%% ms*}")
  done
  python3 - "$line" "${ta[*]}" "${tb[*]}" <<'PY'
import statistics, sys
a = [float(v) for v in sys.argv[2].split()]; b = [float(v) for v in sys.argv[3].split()]
ma, mb = statistics.median(a), statistics.median(b)
print(f"{sys.argv[1]}: median A {ma:.3f} ms/step, B {mb:.3f} ms/step, B/A = {mb / ma:.3f} (min B/A {min(b) / min(a):.3f})")
PY
done <<< "$cases"
