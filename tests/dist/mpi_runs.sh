#!/usr/bin/env bash
# pavedyn — `mpirun -n N pavedyn run` (tests, issue 11): the outputs of N = 2 and 3 ranks are bitwise
# those of a 1-rank run and of a plain run (no mpirun): the CSV files byte for byte (cmp), the JSON
# without its timing/host keys, every HDF5 dataset and attribute but the wall time and the device
# text (h5diff). A fleet without and with the damage stage; a study whose last block is partial;
# --save-forces. With PD_NOMPI_PAVEDYN set to a build without MPI, its outputs are compared too.
# Environment: PAVEDYN, PD_ROOT. Skips (77) without mpirun, h5diff or python3.
. "$PD_ROOT/tests/testutil/cli_test.sh"
pd_need mpirun h5diff python3
export OMP_NUM_THREADS=1
MPIRUN="mpirun --oversubscribe --allow-run-as-root"
same() { pd_same_outputs "$@" ranks; } # same DIR_A DIR_B STEM JSON_A JSON_B WHAT
pd_small_fleet "$tmp/fleet.ini"
"$PAVEDYN" run "$tmp/fleet.ini" --backend simd --json --quiet --save-forces --out-dir "$tmp/p" > "$tmp/p.json" 2>"$tmp/err" \
  && ok "plain run" || bad "plain run: $(cat "$tmp/err")"
for n in 1 2 3; do
  $MPIRUN -n $n "$PAVEDYN" run "$tmp/fleet.ini" --backend simd --json --quiet --save-forces --out-dir "$tmp/m$n" > "$tmp/m$n.json" 2>"$tmp/err"; rc=$?
  [ $rc -eq 0 ] && grep -q "\"ranks\": $n" "$tmp/m$n.json" && ok "mpirun -n $n: exit 0, ranks $n" || bad "mpirun -n $n: rc=$rc $(cat "$tmp/err")"
done
same "$tmp/m1" "$tmp/m2" small "$tmp/m1.json" "$tmp/m2.json" "2 ranks = 1 rank (70 realizations, last block partial, forces saved)"
same "$tmp/m1" "$tmp/m3" small "$tmp/m1.json" "$tmp/m3.json" "3 ranks = 1 rank"
same "$tmp/p" "$tmp/m3" small "$tmp/p.json" "$tmp/m3.json" "3 ranks = the plain run"
# several batches per rank (batches of 10 in blocks of 20): a rank > 0 holds no rows, it spills each
# batch's and streams them to rank 0 one batch per message, then its state; still the plain run's
$MPIRUN -n 3 "$PAVEDYN" run "$tmp/fleet.ini" --backend simd --json --quiet --save-forces --batch 10 --out-dir "$tmp/b3" \
  > "$tmp/b3.json" 2>"$tmp/err" || bad "3 ranks, batches of 10: $(cat "$tmp/err")"
pd_same_outputs "$tmp/p" "$tmp/b3" small "$tmp/p.json" "$tmp/b3.json" "3 ranks, batches of 10 (rows streamed batch by batch) = the plain run" ranks batch_size
[ -z "$(ls -A "$tmp/b3" | grep -e '^\.' -e 'tmp')" ] && ok "no rank's temporary rows file left" || bad "left in the output folder: $(ls -A "$tmp/b3")"
[ "$(ls "$tmp/m3" | grep -c tmp)" -eq 0 ] && ok "no temporaries left" || bad "temporaries left: $(ls "$tmp/m3")"
if [ -n "${PD_NOMPI_PAVEDYN:-}" ]; then
  "$PD_NOMPI_PAVEDYN" run "$tmp/fleet.ini" --backend simd --json --quiet --save-forces --out-dir "$tmp/n" > "$tmp/n.json" 2>/dev/null
  same "$tmp/n" "$tmp/m3" small "$tmp/n.json" "$tmp/m3.json" "3 ranks = the build without MPI ($PD_NOMPI_PAVEDYN)"
fi
# more ranks than blocks: the idle ranks send empty partials
$MPIRUN -n 3 "$PAVEDYN" run "$tmp/fleet.ini" --realizations 15 --backend simd --json --quiet --out-dir "$tmp/few3" > "$tmp/few3.json" 2>&1 \
  && "$PAVEDYN" run "$tmp/fleet.ini" --realizations 15 --backend simd --json --quiet --out-dir "$tmp/few1" > "$tmp/few1.json" 2>&1 \
  && same "$tmp/few1" "$tmp/few3" small "$tmp/few1.json" "$tmp/few3.json" "3 ranks on 1 block = plain" || bad "3 ranks on one block"
# the damage stage
pd_coarse_pavement "$tmp/pav.ini"
sed -e 's/slabs = 5/slabs = 7/; s/slabs_analysed = 1/slabs_analysed = 3/; s/realizations = 70/realizations = 47/; s/stats_block = 20/stats_block = 10/' "$tmp/fleet.ini" > "$tmp/dmg.ini"
printf '[pavement]\nfile = pav.ini\n[damage]\nfatigue = zmd\nwander_offsets = 5\n' >> "$tmp/dmg.ini"
"$PAVEDYN" run "$tmp/dmg.ini" --backend simd --json --quiet --out-dir "$tmp/dp" > "$tmp/dp.json" 2>"$tmp/err" || bad "damage plain: $(cat "$tmp/err")"
$MPIRUN -n 3 "$PAVEDYN" run "$tmp/dmg.ini" --backend simd --json --quiet --out-dir "$tmp/d3" > "$tmp/d3.json" 2>"$tmp/err" || bad "damage 3 ranks: $(cat "$tmp/err")"
same "$tmp/dp" "$tmp/d3" small "$tmp/dp.json" "$tmp/d3.json" "damage stage: 3 ranks = plain (rows, maps, histograms, sample history)"
$MPIRUN -n 3 "$PAVEDYN" run "$tmp/dmg.ini" --backend simd --json --quiet --batch 5 --out-dir "$tmp/d3b" > "$tmp/d3b.json" 2>"$tmp/err" || bad "damage 3 ranks, batches of 5: $(cat "$tmp/err")"
pd_same_outputs "$tmp/dp" "$tmp/d3b" small "$tmp/dp.json" "$tmp/d3b.json" "damage stage: 3 ranks, batches of 5 (damage rows streamed batch by batch) = plain" ranks batch_size
# an input error: exit 2 from the ranks, reported once
printf 'oops\n' >> "$tmp/bad.ini"; cat "$tmp/fleet.ini" >> "$tmp/bad.ini"
out=$($MPIRUN -n 2 "$PAVEDYN" run "$tmp/bad.ini" --quiet --out-dir "$tmp/bad" 2>&1); rc=$?
[ $rc -eq 2 ] && [ "$(echo "$out" | grep -c 'bad.ini:1')" -eq 1 ] && [ ! -e "$tmp/bad" ] && ok "input error under mpirun: exit 2, one message, nothing written" || bad "mpirun input error: rc=$rc $out"
# the stop rule under mpirun: rounds of whole blocks (--stop-round) split over the ranks, the rule
# decided after each round from the merged blocks, so the stop and every output are those of one
# process with the same target (rounds of 3 blocks of 10: the rse first drops below 0.028 after block
# 7, 0.0275, but the rule is checked after blocks 3, 6 (0.0298) and 9 (0.0246): the run stops at 90)
pd_small_fleet "$tmp/rse.ini" 400 10
"$PAVEDYN" run "$tmp/rse.ini" --backend simd --json --quiet --no-figures --target-rse 0.028 --stop-round 3 \
  --out-dir "$tmp/r0" > "$tmp/r0.json" 2>"$tmp/err" || bad "stop rule, plain: $(cat "$tmp/err")"
python3 - "$tmp/r0.json" <<'PY' && ok "stop rule, plain run: stopped by target_rse at the third round end (90 realizations)" || bad "stop rule plain: $(grep -e realizations_done -e stopped_by "$tmp/r0.json")"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["stopped_by"] == "target_rse" and j["realizations_done"] == 90 and j["realizations"] == 400, j["realizations_done"]
assert j["convergence"]["rse"] < 0.028 and j["converged"] + j["diverged"] == 90
PY
for n in 1 2 3; do
  $MPIRUN -n $n "$PAVEDYN" run "$tmp/rse.ini" --backend simd --json --quiet --no-figures --target-rse 0.028 --stop-round 3 \
    --out-dir "$tmp/r$n" > "$tmp/r$n.json" 2>"$tmp/err" || bad "stop rule, mpirun -n $n: $(cat "$tmp/err")"
  same "$tmp/r0" "$tmp/r$n" small "$tmp/r0.json" "$tmp/r$n.json" "stop rule: mpirun -n $n = the plain run (stop, rows, statistics)"
done
# with the damage stage (trace quantity: damage per pass), a round size that does not divide the blocks
"$PAVEDYN" run "$tmp/dmg.ini" --backend simd --json --quiet --no-figures --target-rse 0.2 --stop-round 2 \
  --out-dir "$tmp/dr0" > "$tmp/dr0.json" 2>"$tmp/err" || bad "damage stop rule plain: $(cat "$tmp/err")"
$MPIRUN -n 3 "$PAVEDYN" run "$tmp/dmg.ini" --backend simd --json --quiet --no-figures --target-rse 0.2 --stop-round 2 \
  --out-dir "$tmp/dr3" > "$tmp/dr3.json" 2>"$tmp/err" || bad "damage stop rule 3 ranks: $(cat "$tmp/err")"
same "$tmp/dr0" "$tmp/dr3" small "$tmp/dr0.json" "$tmp/dr3.json" "stop rule with the damage stage: 3 ranks = plain ($(grep -o '"stopped_by": "[a-z_]*"' "$tmp/dr0.json"))"
# several pavements (issue 11): each rank sends every pavement's damage rows, accumulators and
# blocks (partial format version 3); 2 and 3 ranks = the plain run, the second pavement's outputs
# included; the stop rule over both pavements (the 16 in one's larger rse stops the run at 80 of
# 120: tests/dist/stop_rule.sh) gives the plain run's stop under mpirun too
pd_two_pavements "$tmp/two.ini"
"$PAVEDYN" run "$tmp/two.ini" --backend simd --json --quiet --no-figures --out-dir "$tmp/tp" > "$tmp/tp.json" 2>"$tmp/err" || bad "two pavements plain: $(cat "$tmp/err")"
for n in 2 3; do
  $MPIRUN -n $n "$PAVEDYN" run "$tmp/two.ini" --backend simd --json --quiet --no-figures --out-dir "$tmp/t$n" > "$tmp/t$n.json" 2>"$tmp/err" \
    || bad "two pavements, $n ranks: $(cat "$tmp/err")"
  same "$tmp/tp" "$tmp/t$n" small "$tmp/tp.json" "$tmp/t$n.json" "two pavements: mpirun -n $n = plain (both pavements' rows, maps, /pavements/thick)"
done
h5ls "$tmp/t3/small.h5/pavements/thick/realizations/damage_per_pass" 2>/dev/null | grep -q '{47/Inf}' && [ -s "$tmp/t3/small_thick_damage.csv" ] \
  && ok "two pavements, 3 ranks: /pavements/thick/realizations (47 rows), small_thick_damage.csv" || bad "two pavements, 3 ranks: per-pavement outputs"
pd_two_pavements "$tmp/two120.ini" 120
"$PAVEDYN" run "$tmp/two120.ini" --backend simd --json --quiet --no-figures --target-rse 0.2 --stop-round 2 \
  --out-dir "$tmp/tr0" > "$tmp/tr0.json" 2>"$tmp/err" || bad "two pavements stop rule plain: $(cat "$tmp/err")"
$MPIRUN -n 3 "$PAVEDYN" run "$tmp/two120.ini" --backend simd --json --quiet --no-figures --target-rse 0.2 --stop-round 2 \
  --out-dir "$tmp/tr3" > "$tmp/tr3.json" 2>"$tmp/err" || bad "two pavements stop rule 3 ranks: $(cat "$tmp/err")"
grep -q '"realizations_done": 80' "$tmp/tr3.json" && grep -q '"stopped_by": "target_rse"' "$tmp/tr3.json" \
  && ok "two pavements, 3 ranks with the target: stopped by target_rse at 80" || bad "two pavements 3 ranks stop: $(grep -e realizations_done -e stopped_by "$tmp/tr3.json")"
same "$tmp/tr0" "$tmp/tr3" small "$tmp/tr0.json" "$tmp/tr3.json" "two pavements, stop rule: 3 ranks = plain"
pd_done
