#!/usr/bin/env bash
# pavedyn — `pavedyn run --shard K/N` and `pavedyn merge` (tests, issue 11): three shards merged (in
# any order) give exactly the outputs of one run (CSV cmp, JSON but timings and `shards`, h5diff of
# every dataset); parts of another study (seed, a changed vehicle file), overlaps, gaps and files that
# are no partial results are refused with exit 2 and nothing written; merge --json is run --json.
# Environment: PAVEDYN, PD_ROOT. Skips (77) without h5diff or python3.
. "$PD_ROOT/tests/testutil/cli_test.sh"
pd_need h5diff python3
export OMP_NUM_THREADS=2
mkdir -p "$tmp/vehicles" && cp "$PD_ROOT/data/vehicles/single.ini" "$tmp/vehicles/single.ini" && ln -s "$PD_ROOT/data/tires" "$tmp/tires"
cat > "$tmp/fleet.ini" <<INI
[study]
name = small
seed = 11
realizations = 70
slabs = 5
slabs_analysed = 1
stats_block = 20
[vehicle.single]
file = vehicles/single.ini
share = 50 %
[vehicle.four_spring]
file = $PD_ROOT/data/vehicles/four_spring.ini
share = 50 %
[dist.speed]
kind = uniform
min = 35 mph
max = 70 mph
INI
"$PAVEDYN" run "$tmp/fleet.ini" --backend simd --json --quiet --out-dir "$tmp/one" > "$tmp/one.json" 2>"$tmp/err" || bad "single run: $(cat "$tmp/err")"
for k in 1 2 3; do
  "$PAVEDYN" run "$tmp/fleet.ini" --backend simd --quiet --shard $k/3 --batch 7 --json --out-dir "$tmp/parts" > "$tmp/s$k.json" 2>"$tmp/err" \
    || bad "shard $k/3: $(cat "$tmp/err")"
done
python3 - "$tmp"/s1.json "$tmp"/s2.json "$tmp"/s3.json <<'PY' && ok "shards 1..3/3: whole blocks [0,20) [20,40) [40,70), files with study hash, seed, range" || bad "shard ranges"
import json, sys
r = [(json.load(open(p))["first"], json.load(open(p))["next"]) for p in sys.argv[1:]]
assert r == [(0, 20), (20, 40), (40, 70)], r
PY
h5dump -a /study_hash -a /seed -a /first -a /next "$tmp/parts/small_shard_2_of_3.h5" 2>/dev/null | grep -q '(0): 40' \
  && ok "shard file: HDF5 attributes study_hash, seed, first, next" || bad "shard attributes"
P="$tmp/parts/small_shard"
"$PAVEDYN" merge "${P}_3_of_3.h5" "${P}_1_of_3.h5" "${P}_2_of_3.h5" --out-dir "$tmp/m" --json --quiet > "$tmp/m.json" 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok "merge exit 0" || bad "merge rc=$rc $(cat "$tmp/err")"
d=0; for f in $(cd "$tmp/one" && ls *.csv); do cmp -s "$tmp/one/$f" "$tmp/m/$f" || { d=1; echo "  $f differs"; }; done
[ $d -eq 0 ] && ok "merged CSV files = one run's (cmp)" || bad "merged CSV differ"
pd_json_same "$tmp/one.json" "$tmp/m.json" shards && grep -q '"shards": 3' "$tmp/m.json" && ok "merge --json = run --json (shards 3)" || bad "merge json differs"
cmp -s "$tmp/m.json" <(cat "$tmp/m/small_summary.json") && ok "merge --json = the merged STEM_summary.json" || bad "merge stdout vs summary json"
h5diff "$tmp/one/small.h5" "$tmp/m/small.h5" | grep -v -e 'wall_time_s of' -e 'differences found' | grep -q . && bad "merged HDF5 differs" || ok "merged HDF5 = one run's (h5diff: only wall_time_s)"
ls "$tmp/m" | grep -q 'small_convergence.csv' && ok "merge writes the whole output set" || bad "merge output set"
# refusals, nothing written
nx=0
refuse() { # WHAT PATTERN PARTS...
  local what=$1 pat=$2; shift 2
  nx=$((nx+1))
  out=$("$PAVEDYN" merge "$@" --out-dir "$tmp/x$nx" 2>&1); rc=$?
  [ $rc -eq 2 ] && echo "$out" | grep -q "$pat" && [ ! -e "$tmp/x$nx" ] && ok "merge refuses $what (exit 2, nothing written)" || bad "merge $what: rc=$rc $out"
}
refuse "a gap" "gap: realizations \[20, 40) are in no part" "${P}_1_of_3.h5" "${P}_3_of_3.h5"
refuse "a missing end" "gap: realizations \[40, 70) are in no part" "${P}_1_of_3.h5" "${P}_2_of_3.h5"
refuse "an overlap" "overlap: realizations \[0, 20) are in both" "${P}_1_of_3.h5" "${P}_1_of_3.h5" "${P}_2_of_3.h5" "${P}_3_of_3.h5"
"$PAVEDYN" run "$tmp/fleet.ini" --seed 12 --backend simd --quiet --shard 2/3 --out-dir "$tmp/other" >/dev/null 2>&1
refuse "a part of another study (seed)" "belongs to another study" "${P}_1_of_3.h5" "$tmp/other/small_shard_2_of_3.h5" "${P}_3_of_3.h5"
"$PAVEDYN" run "$tmp/fleet.ini" --backend simd --quiet --shard 3/4 --out-dir "$tmp/other4" >/dev/null 2>&1
refuse "a shard of another split that leaves a gap" "gap: realizations \[20, 40)" "${P}_1_of_3.h5" "$tmp/other4/small_shard_3_of_4.h5" "${P}_3_of_3.h5"
echo "not hdf5" > "$tmp/junk.h5"
refuse "a file that is no partial results" "not a pavedyn partial results file" "$tmp/junk.h5"
refuse "a results file" "not a pavedyn partial results file" "$tmp/one/small.h5"
# the vehicle file changed after the shards ran: the study hash no longer matches
echo "; changed" >> "$tmp/vehicles/single.ini"
refuse "shards of a study whose vehicle file changed" "belongs to another study" "${P}_1_of_3.h5" "${P}_2_of_3.h5" "${P}_3_of_3.h5"
out=$("$PAVEDYN" run "$tmp/fleet.ini" --shard 4/3 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q -- "--shard needs K/N" && ok "--shard 4/3: exit 2" || bad "--shard 4/3: rc=$rc $out"
# the stop rule with shards: each shard runs its whole range and keeps one segment per round of
# blocks (format version 2); merge applies the rule at the round ends in index order and discards
# what follows the stop: exactly the single run with the same target (it stops at 90 of 400 here,
# in shard 1 of 3, so the merge drops the rest of shard 1 and shards 2 and 3 whole)
pd_small_fleet "$tmp/rse.ini" 400 10
"$PAVEDYN" run "$tmp/rse.ini" --backend simd --json --quiet --target-rse 0.028 --stop-round 3 --out-dir "$tmp/r1" > "$tmp/r1.json" 2>"$tmp/err" \
  || bad "single run with the target: $(cat "$tmp/err")"
for k in 1 2 3; do
  "$PAVEDYN" run "$tmp/rse.ini" --backend simd --quiet --target-rse 0.028 --stop-round 3 --shard $k/3 --out-dir "$tmp/rp" >/dev/null 2>"$tmp/err" \
    || bad "shard $k/3 with the target: $(cat "$tmp/err")"
done
h5dump -a /segments "$tmp/rp/small_shard_1_of_3.h5" 2>/dev/null | grep -q '(0): 5' && ok "shard 1/3 ([0, 130)): 5 segments (rounds of 30)" || bad "segments attribute"
R="$tmp/rp/small_shard"
"$PAVEDYN" merge "${R}_2_of_3.h5" "${R}_3_of_3.h5" "${R}_1_of_3.h5" --out-dir "$tmp/rm" --json --quiet > "$tmp/rm.json" 2>"$tmp/err" \
  || bad "merge with the target: $(cat "$tmp/err")"
grep -q '"realizations_done": 90' "$tmp/rm.json" && grep -q '"stopped_by": "target_rse"' "$tmp/rm.json" \
  && ok "merge applies the stop rule: realizations_done 90, stopped_by target_rse" || bad "merge stop: $(grep -e realizations_done -e stopped_by "$tmp/rm.json")"
pd_same_outputs "$tmp/r1" "$tmp/rm" small "$tmp/r1.json" "$tmp/rm.json" "shards + merge with the target = the single run with it (CSV, JSON, HDF5)" shards
# several pavements (issue 11): every pavement's damage rows, accumulators and blocks travel in the
# shard files (format version 3); the merge (parts in any order) = the single run, the per-pavement
# outputs included (/pavements/thick/damage and /realizations, small_thick_*.csv)
pd_two_pavements "$tmp/two.ini"
"$PAVEDYN" run "$tmp/two.ini" --backend simd --json --quiet --no-figures --out-dir "$tmp/t1" > "$tmp/t1.json" 2>"$tmp/err" \
  || bad "two pavements, single run: $(cat "$tmp/err")"
for k in 1 2 3; do
  "$PAVEDYN" run "$tmp/two.ini" --backend simd --quiet --no-figures --shard $k/3 --batch 7 --out-dir "$tmp/tp" >/dev/null 2>"$tmp/err" \
    || bad "two pavements, shard $k/3: $(cat "$tmp/err")"
done
T="$tmp/tp/small_shard"
"$PAVEDYN" merge "${T}_2_of_3.h5" "${T}_3_of_3.h5" "${T}_1_of_3.h5" --no-figures --out-dir "$tmp/tm" --json --quiet > "$tmp/tm.json" 2>"$tmp/err" \
  || bad "two pavements, merge: $(cat "$tmp/err")"
h5ls "$tmp/tm/small.h5/pavements/thick/realizations/damage_per_pass" 2>/dev/null | grep -q '{47/Inf}' && [ -s "$tmp/tm/small_thick_damage.csv" ] \
  && ok "two pavements, merge: /pavements/thick/realizations (47 rows), small_thick_damage.csv" || bad "two pavements: per-pavement outputs missing"
pd_same_outputs "$tmp/t1" "$tmp/tm" small "$tmp/t1.json" "$tmp/tm.json" "two pavements: 3 shards merged = the single run (CSV, JSON, HDF5)" shards
# the stop rule over both pavements with shards (the largest rse: the 16 in pavement's drives it
# here, stop at 80 of 120, where the first alone stops at 40: tests/dist/stop_rule.sh): merge
# stops where the single run does
pd_two_pavements "$tmp/two120.ini" 120
"$PAVEDYN" run "$tmp/two120.ini" --backend simd --json --quiet --no-figures --target-rse 0.2 --stop-round 2 --out-dir "$tmp/tr1" > "$tmp/tr1.json" 2>"$tmp/err" \
  || bad "two pavements, single run with the target: $(cat "$tmp/err")"
for k in 1 2 3; do
  "$PAVEDYN" run "$tmp/two120.ini" --backend simd --quiet --no-figures --target-rse 0.2 --stop-round 2 --shard $k/3 --out-dir "$tmp/trp" >/dev/null 2>"$tmp/err" \
    || bad "two pavements, shard $k/3 with the target: $(cat "$tmp/err")"
done
"$PAVEDYN" merge "$tmp/trp/small_shard_3_of_3.h5" "$tmp/trp/small_shard_1_of_3.h5" "$tmp/trp/small_shard_2_of_3.h5" --no-figures \
  --out-dir "$tmp/trm" --json --quiet > "$tmp/trm.json" 2>"$tmp/err" || bad "two pavements, merge with the target: $(cat "$tmp/err")"
grep -q '"realizations_done": 80' "$tmp/trm.json" && grep -q '"stopped_by": "target_rse"' "$tmp/trm.json" \
  && ok "two pavements, merge with the target: stopped by target_rse at 80" || bad "two pavements merge stop: $(grep -e realizations_done -e stopped_by "$tmp/trm.json")"
pd_same_outputs "$tmp/tr1" "$tmp/trm" small "$tmp/tr1.json" "$tmp/trm.json" "two pavements with the target: shards + merge = the single run" shards
# a shard of the previous format (version 2: the first pavement only) is refused with the reason
python3 - "${T}_1_of_3.h5" "$tmp/v2.h5" <<'PY'
import struct, sys
d = bytearray(open(sys.argv[1], "rb").read())
i = d.find(b"PDPARTL1")
assert i >= 0 and struct.unpack_from("=I", d, i + 12)[0] == 3
struct.pack_into("=I", d, i + 12, 2)  # the format version after the magic and the byte-order mark
open(sys.argv[2], "wb").write(d)
PY
refuse "a shard of partial format version 2" "format version 2 (an older pavedyn), this build reads version 3" "$tmp/v2.h5" "${T}_2_of_3.h5" "${T}_3_of_3.h5"
pd_done
