#!/usr/bin/env bash
# pavedyn — peak RSS of each MPI rank against the realizations (issue 11; bench/RESULTS.md "ckpt"):
# `mpirun -n 2 pavedyn run` of a study for two builds (e.g. the one whose rank 1 held its whole
# range's rows until it sent them in one message, and the one that spills them and streams them
# batch by batch), GNU time around each rank. Sizes, not times. Prints build, N, the peak RSS (kB)
# of rank 0 and rank 1, and whether the two builds' outputs are the same.
# Usage: bench_mpi_rss.sh OLD_PAVEDYN NEW_PAVEDYN STUDY STEM [N...]   (default N: 2000 8000)
set -u
OLD=$1; NEW=$2; STUDY=$3; STEM=$4; shift 4
NS=${*:-2000 8000}
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
export OMP_NUM_THREADS=1
MPIRUN="mpirun --oversubscribe --allow-run-as-root --bind-to none"
printf '%-5s %6s %12s %12s\n' build N rss_rank0_kB rss_rank1_kB
for n in $NS; do
  for which in old new; do
    P=$OLD; [ $which = new ] && P=$NEW
    d=$T/$which$n; mkdir -p "$d"
    $MPIRUN -n 2 sh -c '/usr/bin/time -f %M -o "$0/rss.$OMPI_COMM_WORLD_RANK" "$@"' "$d" \
      "$P" run "$STUDY" --realizations "$n" --batch 100 --no-figures --quiet --out-dir "$d/out" > /dev/null 2>&1 \
      || echo "warning: $which N=$n failed"
    printf '%-5s %6s %12s %12s\n' $which $n "$(tail -1 "$d/rss.0")" "$(tail -1 "$d/rss.1")"
  done
  cmp -s "$T/old$n/out/${STEM}_summary.csv" "$T/new$n/out/${STEM}_summary.csv" && cmp -s "$T/old$n/out/${STEM}_dlc.csv" "$T/new$n/out/${STEM}_dlc.csv" \
    && echo "N=$n: outputs of the two builds the same (summary, dlc CSV)" || echo "warning: N=$n: outputs differ"
done
