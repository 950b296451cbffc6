#!/usr/bin/env bash
# pavedyn — `pavedyn run --checkpoint FILE` / `--resume FILE` (tests, issue 11): a run killed with
# SIGKILL mid-way and resumed from its checkpoint writes exactly the outputs of an uninterrupted run
# (CSV cmp, JSON but timings, h5diff); a checkpoint of another study (seed, realizations) or another
# build, and a file that is no checkpoint, are refused with exit 2 and nothing written.
# Environment: PAVEDYN, PD_ROOT. Skips (77) without h5diff or python3.
. "$PD_ROOT/tests/testutil/cli_test.sh"
pd_need h5diff python3
export OMP_NUM_THREADS=2
pd_small_fleet "$tmp/fleet.ini" 400 20
run() { "$PAVEDYN" run "$tmp/fleet.ini" --backend simd --batch 20 --quiet "$@"; }
run --json --out-dir "$tmp/full" > "$tmp/full.json" 2>"$tmp/err" || bad "uninterrupted run: $(cat "$tmp/err")"
# The kill waits on a condition, not on a time: the run is paused (SIGSTOP) while its checkpoint is
# read, so it cannot finish or write another one between the read and the kill; it is killed
# (SIGKILL) as soon as the checkpoint names a block boundary strictly inside (0, 400), else it
# continues. A run that ends before such a checkpoint was seen (a very fast machine) is tried again
# with a shorter checkpoint period, at most 3 times.
# alive PID: the process runs or is stopped (not ended; a zombie is ended: it waits for `wait`)
alive() { local st; st=$(sed 's/.*) //' /proc/$1/stat 2>/dev/null | cut -d' ' -f1); [ -n "$st" ] && [ "$st" != Z ]; }
ck_next() { h5dump -a /next "$1" 2>/dev/null | sed -n 's/.*(0): \([0-9]*\).*/\1/p'; }
nxt=; finished=0
for every in 0.2 0.05 0.01; do
  rm -rf "$tmp/ck.h5" "$tmp"/ck.h5.tmp* "$tmp/out"
  # the binary itself in the background (a shell function would leave it running when killed)
  "$PAVEDYN" run "$tmp/fleet.ini" --backend simd --batch 20 --quiet --checkpoint "$tmp/ck.h5" --checkpoint-every $every \
    --out-dir "$tmp/out" > /dev/null 2>&1 &
  pid=$!
  nxt=; finished=1
  for i in $(seq 1 6000); do
    alive $pid && kill -STOP $pid 2>/dev/null || break   # the run ended
    if [ -s "$tmp/ck.h5" ]; then
      n=$(ck_next "$tmp/ck.h5")
      if [ -n "$n" ] && [ "$n" -gt 0 ] && [ "$n" -lt 400 ]; then
        kill -9 $pid; finished=0; break
      fi
    fi
    kill -CONT $pid 2>/dev/null
    sleep 0.02
  done
  wait $pid 2>/dev/null
  [ $finished -eq 0 ] && break
  echo "note: the run ended before a checkpoint inside (0, 400) was seen (checkpoint every $every s); again"
done
nxt=$(ck_next "$tmp/ck.h5")
[ -n "$nxt" ] && [ "$nxt" -gt 0 ] && [ "$nxt" -lt 400 ] && [ $((nxt % 20)) -eq 0 ] && [ ! -e "$tmp/out/small.h5" ] \
  && ok "killed mid-way (SIGKILL) with a checkpoint at realization $nxt (a block boundary), no output committed" \
  || bad "checkpoint before the kill: next=$nxt $(ls "$tmp/out" 2>&1)"
# Atomicity: ck.h5 itself is always a complete checkpoint (its /next was read above, and the resume
# below uses it). A temporary beside it is expected only when the SIGKILL landed in the middle of a
# checkpoint write (SIGKILL cannot be caught; with --checkpoint-every 0.2 that happens often under
# ASan): it must then be a temporary of the checkpoint's own name, never a second final file.
left=$(ls "$tmp" | grep -v '^ck\.h5$' | grep 'ck\.h5' || true)
if [ -n "$left" ] && echo "$left" | grep -qv 'ck\.h5\.tmp'; then
  bad "checkpoint: unexpected file(s) beside ck.h5: $left"
else
  ok "checkpoint written atomically (ck.h5 complete; temporaries only of a write the kill interrupted)"
fi
run --json --resume "$tmp/ck.h5" --out-dir "$tmp/out" > "$tmp/res.json" 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok "resume exit 0" || bad "resume rc=$rc $(cat "$tmp/err")"
d=0; for f in $(cd "$tmp/full" && ls *.csv); do cmp -s "$tmp/full/$f" "$tmp/out/$f" || { d=1; echo "  $f differs"; }; done
[ $d -eq 0 ] && ok "resumed CSV files = the uninterrupted run's (cmp)" || bad "resumed CSV differ"
pd_json_same "$tmp/full.json" "$tmp/res.json" && ok "resumed JSON = the uninterrupted run's" || bad "resumed json differs"
h5diff "$tmp/full/small.h5" "$tmp/out/small.h5" | grep -v -e 'wall_time_s of' -e 'differences found' | grep -q . && bad "resumed HDF5 differs" || ok "resumed HDF5 = the uninterrupted run's (h5diff)"
ls "$tmp/out" | grep -q '\.tmp\.' && bad "temporaries of the killed run left" || ok "the killed run's temporaries removed"
# a resumed run that checkpoints again: still the same outputs
run --resume "$tmp/ck.h5" --checkpoint "$tmp/ck2.h5" --checkpoint-every 0.1 --out-dir "$tmp/out2" > /dev/null 2>&1
[ -s "$tmp/ck2.h5" ] && cmp -s "$tmp/full/small_summary.csv" "$tmp/out2/small_summary.csv" && cmp -s "$tmp/full/small_convergence.csv" "$tmp/out2/small_convergence.csv" \
  && ok "resume + checkpoint again: same outputs, new checkpoint" || bad "resume with checkpoint"
# refusals
nx=0
refuse() { # WHAT PATTERN ARGS...
  local what=$1 pat=$2; shift 2
  nx=$((nx+1))
  out=$(run "$@" --out-dir "$tmp/x$nx" 2>&1); rc=$?
  [ $rc -eq 2 ] && echo "$out" | grep -q "$pat" && [ ! -e "$tmp/x$nx" ] && ok "resume refuses $what (exit 2, nothing written)" || bad "resume $what: rc=$rc $out"
}
refuse "a checkpoint of another study (seed)" "another study\|has seed" --resume "$tmp/ck.h5" --seed 12
refuse "a checkpoint of another study (realizations)" "another study" --resume "$tmp/ck.h5" --realizations 500
"$PAVEDYN" run "$tmp/fleet.ini" --backend simd --quiet --shard 1/2 --out-dir "$tmp/sh" >/dev/null 2>&1
refuse "a shard file" "not a checkpoint" --resume "$tmp/sh/small_shard_1_of_2.h5"
refuse "a file that is no partial results" "not a pavedyn partial results file" --resume "$tmp/full/small.h5"
# another build: the build id inside the stored bytes changed (the dataset is stored contiguously)
python3 - "$tmp/ck.h5" "$tmp/ckb.h5" <<'PY'
import sys
d = bytearray(open(sys.argv[1], "rb").read())
i = d.find(b"PDPARTL1")
assert i >= 0
d[i + 16] ^= 0x01  # first character of the build id
open(sys.argv[2], "wb").write(d)
PY
refuse "a checkpoint of another build" "written by pavedyn build" --resume "$tmp/ckb.h5"
out=$(run --checkpoint-every 0 --checkpoint "$tmp/c.h5" 2>&1); rc=$?
[ $rc -eq 2 ] && ok "--checkpoint-every 0: exit 2" || bad "--checkpoint-every 0: rc=$rc"
# several pavements (issue 11): the checkpoint holds every pavement's damage rows, accumulators and
# blocks (format version 3); SIGKILL mid-way and resume = the uninterrupted run, the second
# pavement's outputs included (/pavements/thick, small_thick_*.csv)
pd_two_pavements "$tmp/two.ini" 160
trun() { "$PAVEDYN" run "$tmp/two.ini" --backend simd --batch 10 --quiet --no-figures "$@"; }
trun --json --out-dir "$tmp/tfull" > "$tmp/tfull.json" 2>"$tmp/err" || bad "two pavements, uninterrupted: $(cat "$tmp/err")"
"$PAVEDYN" run "$tmp/two.ini" --backend simd --batch 10 --quiet --no-figures --checkpoint "$tmp/tck.h5" --checkpoint-every 0.2 \
  --out-dir "$tmp/tout" > /dev/null 2>&1 &
pid=$!
for i in $(seq 1 600); do [ -s "$tmp/tck.h5" ] && break; sleep 0.1; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
tn=$(h5dump -a /next "$tmp/tck.h5" 2>/dev/null | sed -n 's/.*(0): \([0-9]*\).*/\1/p')
[ -n "$tn" ] && [ "$tn" -gt 0 ] && [ "$tn" -lt 160 ] && [ ! -e "$tmp/tout/small.h5" ] \
  && ok "two pavements: killed mid-way (SIGKILL) with a checkpoint at realization $tn" || bad "two pavements checkpoint: next=$tn"
trun --json --resume "$tmp/tck.h5" --out-dir "$tmp/tout" > "$tmp/tres.json" 2>"$tmp/err" || bad "two pavements, resume: $(cat "$tmp/err")"
[ -s "$tmp/tout/small_thick_damage.csv" ] && h5ls "$tmp/tout/small.h5/pavements/thick/realizations/damage_per_pass" 2>/dev/null | grep -q '{160/Inf}' \
  && ok "two pavements, resumed: /pavements/thick/realizations (160 rows), small_thick_damage.csv" || bad "two pavements resumed outputs"
pd_same_outputs "$tmp/tfull" "$tmp/tout" small "$tmp/tfull.json" "$tmp/tres.json" "two pavements: resumed after SIGKILL = the uninterrupted run (CSV, JSON, HDF5)"
# a checkpoint of the previous format (version 2: the first pavement only) is refused with the reason
python3 - "$tmp/tck.h5" "$tmp/tck2.h5" <<'PY'
import struct, sys
d = bytearray(open(sys.argv[1], "rb").read())
i = d.find(b"PDPARTL1")
assert i >= 0 and struct.unpack_from("=I", d, i + 12)[0] == 3
struct.pack_into("=I", d, i + 12, 2)
open(sys.argv[2], "wb").write(d)
PY
out=$(trun --resume "$tmp/tck2.h5" --out-dir "$tmp/tx" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "format version 2 (an older pavedyn), this build reads version 3" && [ ! -e "$tmp/tx" ] \
  && ok "resume refuses a checkpoint of partial format version 2 (exit 2, nothing written)" || bad "v2 checkpoint: rc=$rc $out"
pd_done
