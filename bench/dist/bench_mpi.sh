#!/usr/bin/env bash
# pavedyn — MPI scaling of `pavedyn run` (issue 11; bench/RESULTS.md "MPI ranks"): the same study on
# 1 rank x 1 thread and 2 ranks x 1 thread (and 1 rank x 2 threads for reference), interleaved
# REPS times so that a loaded machine slows all alike; prints each wall time and CPU time (user +
# sys of mpirun and its ranks, GNU time), the medians, the speed-up T(1 rank) / T(2 ranks) and the
# efficiency speed-up / 2, and checks that the outputs are identical. It also times mpirun's own
# start and end (`mpirun -n R pavedyn --version`: no MPI_Init, no study), the fixed cost L of the
# model in bench/RESULTS.md, and prints the efficiency with L taken out of both runs.
# Usage: bench_mpi.sh PAVEDYN [REALIZATIONS] [REPS] [OUTDIR]
# Environment: PAVEMENT=1 adds the default study's pavement (data/pavements/baseline.ini: the damage
# stage and its once-per-run plan, which every rank builds); STATS_BLOCK (default 100).
set -eu
P=$1; N=${2:-600}; REPS=${3:-3}; OUT=${4:-$(mktemp -d)}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$OUT"
export OMP_NUM_THREADS=1
MPIRUN="mpirun --oversubscribe --allow-run-as-root --bind-to none"
cat > "$OUT/fleet.ini" <<INI
[study]
name = bench
seed = 3
realizations = $N
slabs = 10
slabs_analysed = 6
stats_block = ${STATS_BLOCK:-100}
[vehicle.single]
file = $ROOT/data/vehicles/single.ini
share = 30 %
[vehicle.walking_beam]
file = $ROOT/data/vehicles/walking_beam.ini
share = 30 %
[vehicle.four_spring]
file = $ROOT/data/vehicles/four_spring.ini
share = 40 %
[dist.speed]
kind = normal
mean = 55 mph
sd = 8 mph
min = 35 mph
max = 70 mph
INI
if [ "${PAVEMENT:-0}" = 1 ]; then printf '[pavement]\nfile = %s/data/pavements/baseline.ini\n' "$ROOT" >> "$OUT/fleet.ini"; fi
# t CMD...: "WALL s CPU c" (GNU time of the command and the children it waited for)
t() {
  /usr/bin/time -f "%e %U %S" -o "$OUT/t.tmp" "$@" > /dev/null 2>&1
  awk '{ printf "%.2f s %.2f c", $1, $2 + $3 }' "$OUT/t.tmp"
}
: > "$OUT/times"
for r in $(seq 1 "$REPS"); do
  l1=$(t $MPIRUN -n 1 "$P" --version)
  l2=$(t $MPIRUN -n 2 "$P" --version)
  a=$(t $MPIRUN -n 1 "$P" run "$OUT/fleet.ini" --backend simd --threads 1 --quiet --no-figures --out-dir "$OUT/r1")
  b=$(t $MPIRUN -n 2 "$P" run "$OUT/fleet.ini" --backend simd --threads 1 --quiet --no-figures --out-dir "$OUT/r2")
  c=$(t "$P" run "$OUT/fleet.ini" --backend simd --threads 2 --quiet --no-figures --out-dir "$OUT/t2")
  echo "rep $r: 1 rank x 1 thread $a, 2 ranks x 1 thread $b, 1 rank x 2 threads (no mpirun) $c; mpirun alone -n 1 $l1, -n 2 $l2  (load $(cut -d' ' -f1 /proc/loadavg))" | tee -a "$OUT/times"
done
cmp -s "$OUT/r1/bench_summary.csv" "$OUT/r2/bench_summary.csv" && echo "outputs identical (summary CSV)" || echo "OUTPUTS DIFFER"
python3 - "$OUT/times" <<'PY'
import re, statistics, sys
rows = [list(map(float, re.findall(r"([0-9.]+) [sc]\b", l))) for l in open(sys.argv[1])]
# per row: wall, cpu of 1 rank, 2 ranks, 2 threads, mpirun -n 1 alone, mpirun -n 2 alone
m = [statistics.median(c) for c in zip(*rows)]
w1, c1, w2, c2, wt, ct, l1, _, l2, _ = m
print("median wall: 1 rank %.2f s, 2 ranks %.2f s, 2 threads %.2f s; speed-up 1->2 ranks %.3f, efficiency %.3f; "
      "2 ranks / 2 threads %.3f" % (w1, w2, wt, w1 / w2, w1 / w2 / 2, w2 / wt))
print("median CPU (user+sys): 1 rank %.2f s, 2 ranks %.2f s (CPU efficiency %.3f), 2 threads %.2f s"
      % (c1, c2, c1 / c2, ct))
print("mpirun alone: -n 1 %.2f s, -n 2 %.2f s wall; efficiency without it (1 rank - L1) / 2 (2 ranks - L2): %.3f"
      % (l1, l2, (w1 - l1) / (w2 - l2) / 2))
print("same-rep speed-ups:", " ".join("%.3f" % (r[0] / r[2]) for r in rows))
PY
