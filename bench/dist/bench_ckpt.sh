#!/usr/bin/env bash
# pavedyn — what `pavedyn run --checkpoint FILE` costs as the run grows (issue 11; bench/RESULTS.md
# "ckpt"): bytes written per checkpoint and peak RSS against the realizations, for two builds (e.g.
# the one that rewrote every row at every checkpoint and the one with row files). Sizes, not times:
# a loaded machine does not change them. For each build and each N: one run of the embedded baseline
# study (three vehicle types, the damage stage over the baseline pavement: about 2.9 kB of rows per
# realization) with --checkpoint-every 1 s and --batch 100 (a checkpoint can fall on every
# statistics block), watched every 0.1 s: each checkpoint seen (its /next) adds the bytes it wrote
# (the checkpoint file, plus the newest row file when there is one); then (NEW only: the same code
# in both) the same run without --checkpoint. Prints per run: checkpoints seen, bytes written by the
# last one seen and their mean, the checkpoint file's size then, and GNU time's peak RSS (kB).
# Usage: bench_ckpt.sh OLD_PAVEDYN NEW_PAVEDYN [N...]   (default N: 2000 8000)
# Environment: STUDY=FILE runs that study instead of the embedded one (e.g. one without [pavement],
# whose peak RSS is not set by the damage plan's construction); its stem must be STEM (default
# baseline) for the output check.
set -u
OLD=$1; NEW=$2; shift 2
NS=${*:-2000 8000}
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
export OMP_NUM_THREADS=2
STUDY=${STUDY:-}; STEM=${STEM:-baseline}
next_of() { h5dump -a /next "$1" 2>/dev/null | sed -n 's/.*(0): \([0-9]*\).*/\1/p'; }
printf '%-5s %6s %11s %9s %16s %14s %14s %12s %12s\n' build N checkpoints last_next bytes_last_ckpt bytes_mean_ckpt ckpt_file_last rss_ckpt_kB rss_plain_kB
for n in $NS; do
  for which in old new; do
    P=$OLD; [ $which = new ] && P=$NEW
    d=$T/$which$n; mkdir -p "$d"
    /usr/bin/time -f %M -o "$d/rss" "$P" run $STUDY --realizations "$n" --batch 100 --no-figures --quiet --out-dir "$d/out" \
      --checkpoint "$d/ck.h5" --checkpoint-every 1 > /dev/null 2> "$d/err" &
    pid=$!
    last=; cnt=0; sum=0; lastb=0; lastn=0; lastf=0
    while kill -0 $pid 2>/dev/null; do
      if [ -s "$d/ck.h5" ]; then
        nx=$(next_of "$d/ck.h5")
        if [ -n "$nx" ] && [ "$nx" != "$last" ]; then
          last=$nx
          f=$(stat -c %s "$d/ck.h5" 2>/dev/null || echo 0)
          rf=$(ls -t "$d"/ck.h5.rows.* 2>/dev/null | grep -v '\.tmp\.' | head -1)
          r=0; [ -n "$rf" ] && r=$(stat -c %s "$rf" 2>/dev/null || echo 0)
          b=$((f + r)); cnt=$((cnt + 1)); sum=$((sum + b)); lastb=$b; lastn=$nx; lastf=$f
        fi
      fi
      sleep 0.1
    done
    wait $pid
    if [ $which = new ]; then
      /usr/bin/time -f %M -o "$d/rss0" "$P" run $STUDY --realizations "$n" --batch 100 --no-figures --quiet --out-dir "$d/out0" > /dev/null 2>&1
      cmp -s "$d/out/${STEM}_summary.csv" "$d/out0/${STEM}_summary.csv" || echo "warning: N=$n: outputs differ with --checkpoint"
      cmp -s "$d/out/${STEM}_summary.csv" "$T/old$n/out/${STEM}_summary.csv" || echo "warning: N=$n: old and new outputs differ"
    else
      echo "-" > "$d/rss0"
    fi
    mean=0; [ $cnt -gt 0 ] && mean=$((sum / cnt))
    printf '%-5s %6s %11s %9s %16s %14s %14s %12s %12s\n' $which $n $cnt $lastn $lastb $mean $lastf \
      "$(tail -1 "$d/rss")" "$(tail -1 "$d/rss0")"
  done
done
