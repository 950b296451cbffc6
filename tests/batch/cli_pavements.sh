#!/usr/bin/env bash
# pavedyn — several pavements of a study (tests, batch module; issue 11 "Traffic"): [pavement.NAME]
# and [damage.NAME]: the `damage` key is the first pavement's, `pavements` lists all; a pavement that
# is the same file as the first gives identical damage; a thicker slab (same temperature difference)
# less damage; a [damage.NAME]
# without the daytime gradient less damage (sanity); the stop rule runs over every pavement;
# input errors file:line, exit 2; HDF5 groups and figures per pavement; --shard runs (the
# distributed modes bitwise: tests/dist/shards.sh, checkpoint.sh, mpi_runs.sh).
# Environment: PAVEDYN (binary), PD_ROOT (source tree).
. "$PD_ROOT/tests/testutil/cli_test.sh"

pav() { # pav FILE THICKNESS
cat > "$tmp/$1" <<INI
[pavement]
slabs = 3
slab_length = 30 ft
node_spacing = 12 in
subgrade_k = 200 pci
[concrete]
thickness = $2
modulus = 4e6 psi
poisson = 0.15
modulus_of_rupture = 650 psi
[lane]
width = 12 ft
INI
}
pav pav.ini "14 in"
pav thick.ini "16 in"
# lines 1-18: the fleet; sections appended from line 19
cat > "$tmp/base.ini" <<INI
[study]
name = small
seed = 5
realizations = 24
slab_length = 30 ft
slabs = 7
slabs_analysed = 3
station_spacing = 1 ft
[vehicle.single]
file = $PD_ROOT/data/vehicles/single.ini
share = 50 %
[vehicle.four_spring]
file = $PD_ROOT/data/vehicles/four_spring.ini
share = 50 %
[dist.speed]
kind = uniform
min = 45 mph
max = 65 mph
INI
mk() { cp "$tmp/base.ini" "$tmp/$1"; cat >> "$tmp/$1"; }
mk one.ini <<INI
[pavement]
file = pav.ini
[damage]
wander_offsets = 5
INI
mk four.ini <<INI
[pavement]
file = pav.ini
[damage]
wander_offsets = 5
[pavement.copy]
file = pav.ini
[pavement.thick]
file = thick.ini
[damage.thick]
gradient = 1.3125 degF/in
[pavement.night]
file = pav.ini
[damage.night]
gradient = 0 degF/in
INI
o1=$("$PAVEDYN" run "$tmp/one.ini" --out-dir "$tmp/o1" --json --no-figures 2>"$tmp/e1"); r1=$?
o4=$("$PAVEDYN" run "$tmp/four.ini" --out-dir "$tmp/o4" --json --no-figures 2>"$tmp/e4"); r4=$?
if [ $r1 -ne 0 ] || [ $r4 -ne 0 ]; then
  bad "runs: rc=$r1/$r4 $(tail -2 "$tmp/e1") $(tail -2 "$tmp/e4")"
else
  printf '%s\n' "$o1" > "$tmp/j1.json"; printf '%s\n' "$o4" > "$tmp/j4.json"
  res=$(python3 - "$tmp/j1.json" "$tmp/j4.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
out = []
def ok(c, m): out.append(("PASS: " if c else "FAIL: ") + m)
ok("pavements" not in a, "one pavement: no `pavements` key (the JSON of issue 9 unchanged)")
p = b.get("pavements", [])
ok([x["name"] for x in p] == ["default", "copy", "thick", "night"], "pavements listed in file order, [pavement] = default: %s" % [x.get("name") for x in p])
ok(len(p) == 4 and p[0]["damage"] == b["damage"], "`damage` is the first pavement's")
ok(len(p) == 4 and b["damage"] == a["damage"], "the first pavement's damage equals the one-pavement run's")
ok(len(p) == 4 and p[1]["damage"] == p[0]["damage"], "the same pavement file twice: identical damage objects")
if len(p) == 4:
    d0 = p[0]["damage"]["fleet"]["damage_per_pass_mean"]; dt = p[2]["damage"]["fleet"]["damage_per_pass_mean"]
    dn = p[3]["damage"]["fleet"]["damage_per_pass_mean"]
    # the same 21 degF top-bottom difference (1.5 degF/in x 14 in = 1.3125 degF/in x 16 in): at a
    # fixed gradient the thicker slab curls under a larger difference and can take more damage
    ok(0 < dt < d0, "16 in slab, same 21 degF difference: less damage per pass than 14 in (%.4g < %.4g)" % (dt, d0))
    ok(0 <= dn < d0, "[damage.night] gradient 0: less damage than the daytime +1.5 degF/in (%.4g < %.4g)" % (dn, d0))
    ok(all(set(x["damage"].keys()) == set(d0 and p[0]["damage"].keys()) for x in p), "every pavement's damage has the same keys")
print("\n".join(out))
PY
)
  echo "$res"
  pass=$((pass + $(echo "$res" | grep -c '^PASS'))); fail=$((fail + $(echo "$res" | grep -c '^FAIL')))
fi
# CSV per pavement: the first pavement's names unchanged, the others STEM_<pavement>_*.csv
if [ $r4 -eq 0 ]; then
  okf=1
  for f in damage damage_map damage_regions damage_ecdf stress_history stress_cycles; do
    [ -s "$tmp/o4/small_$f.csv" ] || okf=0
    for p in copy thick night; do [ -s "$tmp/o4/small_${p}_$f.csv" ] || okf=0; done
    [ -e "$tmp/o1/small_default_$f.csv" ] && okf=0
  done
  [ $okf -eq 1 ] && ok "CSV per pavement: small_*.csv (first) and small_{copy,thick,night}_*.csv" || bad "CSV per pavement: $(ls "$tmp/o4")"
  same=1
  for f in damage damage_map damage_regions damage_ecdf stress_history stress_cycles; do
    cmp -s "$tmp/o4/small_$f.csv" "$tmp/o4/small_copy_$f.csv" || same=0
    cmp -s "$tmp/o4/small_$f.csv" "$tmp/o1/small_$f.csv" || same=0
  done
  [ $same -eq 1 ] && ok "the copy's CSV files are byte-identical to the first's (and to the one-pavement run's)" \
    || bad "copy CSV differ"
  cmp -s "$tmp/o4/small_damage.csv" "$tmp/o4/small_thick_damage.csv" && bad "thick CSV equals the first's" \
    || ok "the 16 in pavement's small_thick_damage.csv differs"
fi
# only [pavement.NAME] (no [pavement]): the same damage stage as [pavement] (wander default included)
mk named.ini <<INI
[pavement.a]
file = pav.ini
[damage]
wander_offsets = 5
INI
o7=$("$PAVEDYN" run "$tmp/named.ini" --out-dir "$tmp/o7" --json --no-figures 2>"$tmp/e7"); r7=$?
if [ $r7 -eq 0 ] && [ $r1 -eq 0 ]; then
  printf '%s\n' "$o7" > "$tmp/j7.json"
  python3 - "$tmp/j1.json" "$tmp/j7.json" <<'PY' && ok "only [pavement.a]: damage identical to [pavement]'s" || bad "only [pavement.a]: damage differs"
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
sys.exit(0 if a["damage"] == b["damage"] and "pavements" not in b else 1)
PY
else
  bad "only [pavement.a]: rc=$r7 $(tail -2 "$tmp/e7")"
fi
# the stop rule over every pavement (largest rse): runs and reports stopped_by
out=$("$PAVEDYN" run "$tmp/four.ini" --set study.stats_block=4 --target-rse 0.9 --out-dir "$tmp/o5" --json \
      --no-figures 2>"$tmp/e5"); rc=$?
[ $rc -eq 0 ] && echo "$out" | grep -q '"stopped_by"' && ok "--target-rse with several pavements runs" \
  || bad "--target-rse: rc=$rc $(tail -2 "$tmp/e5")"

expect() {
  out=$("$PAVEDYN" check "$tmp/$1" 2>&1); rc=$?
  [ $rc -eq 2 ] && echo "$out" | grep -q "$1:$2: .*$3" && ok "check $1: $1:$2: $3 (exit 2)" || bad "check $1: rc=$rc $out"
}
mk dup.ini <<INI
[pavement]
file = pav.ini
[pavement.default]
file = pav.ini
INI
expect dup.ini 21 "used twice"
mk nofile.ini <<INI
[pavement.a]
file = nosuch.ini
INI
expect nofile.ini 20 "cannot open pavement file 'nosuch.ini'"
mk nodmg.ini <<INI
[pavement.a]
file = pav.ini
[damage.b]
gradient = 0 degF/in
INI
expect nodmg.ini 21 "no pavement named 'b'"
mk badname.ini <<INI
[pavement.a"b]
file = pav.ini
INI
expect badname.ini 19 "not an identifier"
# HDF5 per pavement: the first's /damage and /realizations/damage_* unchanged, the others'
# /pavements/NAME/damage and /pavements/NAME/realizations/damage_*; the copy's equal the first's
if [ $r4 -eq 0 ] && command -v h5diff >/dev/null; then
  okh=1
  for p in copy thick night; do
    for o in damage/fleet damage/points realizations/damage_per_pass realizations/damage_point; do
      h5ls "$tmp/o4/small.h5/pavements/$p/$o" >/dev/null 2>&1 || okh=0
    done
  done
  h5ls "$tmp/o1/small.h5/pavements" >/dev/null 2>&1 && okh=0
  [ $okh -eq 1 ] && ok "HDF5 per pavement: /pavements/{copy,thick,night}/damage and /realizations (none with one pavement)" \
    || bad "HDF5 per pavement: $(h5ls -r "$tmp/o4/small.h5" | grep pavements | head -3)"
  d=$(h5diff "$tmp/o4/small.h5" "$tmp/o4/small.h5" /damage /pavements/copy/damage 2>&1; \
      h5diff "$tmp/o4/small.h5" "$tmp/o4/small.h5" /realizations/damage_point /pavements/copy/realizations/damage_point 2>&1; \
      h5diff "$tmp/o1/small.h5" "$tmp/o4/small.h5" /damage /damage 2>&1)
  echo "$d" | grep -v -e 'differences found' -e 'pavement_file of' | grep -q . && bad "copy's HDF5 damage differs: $(echo "$d" | head -3)" \
    || ok "/pavements/copy/damage and its rows = /damage and /realizations/damage_point; /damage = the one-pavement run's"
  h5diff -q "$tmp/o4/small.h5" "$tmp/o4/small.h5" /realizations/damage_per_pass /pavements/thick/realizations/damage_per_pass >/dev/null 2>&1 \
    && bad "thick rows equal the first's" || ok "/pavements/thick/realizations/damage_per_pass differs from the first's"
fi
# figures per pavement (gnuplot): STEM_NAME_damage_*.png from STEM_NAME_damage_*.csv
if command -v gnuplot >/dev/null; then
  mk two.ini <<INI
[pavement]
file = pav.ini
[damage]
wander_offsets = 5
[pavement.thick]
file = thick.ini
INI
  "$PAVEDYN" run "$tmp/two.ini" --out-dir "$tmp/o8" --quiet >/dev/null 2>"$tmp/e8" || bad "two pavements with figures: $(tail -2 "$tmp/e8")"
  okf=1
  for f in damage_map damage_regions damage_ecdf stress_history; do
    [ -s "$tmp/o8/small_$f.png" ] && [ -s "$tmp/o8/small_thick_$f.png" ] || okf=0
    grep -q "small_thick_$f.csv" "$tmp/o8/small_thick_$f.gp" || okf=0
    grep -q "pavement thick" "$tmp/o8/small_thick_$f.gp" || okf=0
    grep -q "thick" "$tmp/o8/small_$f.gp" && okf=0
  done
  grep -q "small_thick_stress_cycles.csv" "$tmp/o8/small_thick_stress_history.gp" || okf=0
  [ $okf -eq 1 ] && ok "figures per pavement: small_thick_{damage_map,damage_regions,damage_ecdf,stress_history}.png from its own CSV" \
    || bad "figures per pavement: $(ls "$tmp/o8" | grep -c png) PNG"
  # a rerun without figures into the same folder removes every pavement's figures of the earlier run
  # (the folder never mixes two runs), and a killed run's temporaries of any pavement are cleaned
  : > "$tmp/o8/small_thick_damage_map.csv.tmp.999999999"
  "$PAVEDYN" run "$tmp/two.ini" --out-dir "$tmp/o8" --quiet --no-figures >/dev/null 2>"$tmp/e9" || bad "rerun: $(tail -2 "$tmp/e9")"
  [ ! -e "$tmp/o8/small_damage_map.png" ] && [ ! -e "$tmp/o8/small_thick_damage_map.png" ] && [ ! -e "$tmp/o8/small_thick_stress_history.gp" ] \
    && [ -s "$tmp/o8/small_thick_damage_map.csv" ] && [ ! -e "$tmp/o8/small_thick_damage_map.csv.tmp.999999999" ] \
    && ok "rerun --no-figures: the earlier figures of both pavements removed, a stale temporary of the second cleaned" \
    || bad "rerun: $(ls "$tmp/o8" | grep -e thick -e tmp | tr '\n' ' ')"
fi
# the distributed modes run several pavements (partial format 3; bitwise: tests/dist/*.sh)
out=$("$PAVEDYN" run "$tmp/four.ini" --shard 1/2 --no-figures --out-dir "$tmp/o6" 2>&1); rc=$?
[ $rc -eq 0 ] && [ -s "$tmp/o6/small_shard_1_of_2.h5" ] && ok "--shard with four pavements runs" || bad "--shard: rc=$rc $out"

pd_done
