#!/usr/bin/env bash
# pavedyn — the stop rule `pavedyn run --target-rse X` (tests, issue 11): the realizations run in
# rounds of --stop-round whole blocks (default 10) and the run stops at the first round end (from
# the second block on) where the relative standard error of the fleet's mean trace quantity (DLC
# here: no [pavement]) is below X; the JSON says realizations_done and stopped_by; the result does
# not depend on the batch size or the thread count; a target that is not reached runs the study's
# count (stopped_by count); bad values exit 2; with several pavements the largest rse over them
# drives the rule. (MPI ranks: tests/dist/mpi_runs.sh.)
# Environment: PAVEDYN, PD_ROOT. Skips (77) without python3.
. "$PD_ROOT/tests/testutil/cli_test.sh"
pd_need python3
pd_small_fleet "$tmp/fleet.ini" 1000 20
OMP_NUM_THREADS=2 "$PAVEDYN" run "$tmp/fleet.ini" --backend simd --target-rse 0.015 --json --quiet --out-dir "$tmp/a" > "$tmp/a.json" 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok "run --target-rse 0.015: exit 0" || bad "target run rc=$rc $(cat "$tmp/err")"
# rounds of 10 blocks of 20: checked after 200, 400, ... realizations only
cat > "$tmp/check.py" <<'PY'
import csv, json, sys
j = json.load(open(sys.argv[1])); rows = list(csv.DictReader(open(sys.argv[2]))); per = int(sys.argv[3])
n = j["realizations_done"]
assert j["stopped_by"] == "target_rse" and j["realizations"] == 1000 and 0 < n < 1000 and n % per == 0, (n, j["stopped_by"])
assert int(rows[-1]["realizations"]) == n and float(rows[-1]["rse"]) < 0.015
ends = [r for r in rows[1:-1] if int(r["realizations"]) % per == 0]
assert all(float(r["rse"]) >= 0.015 for r in ends), [r["rse"] for r in ends]
assert j["converged"] + j["diverged"] == n and j["convergence"]["rse"] < 0.015
print("stopped after", n, "realizations")
PY
python3 "$tmp/check.py" "$tmp/a.json" "$tmp/a/small_convergence.csv" 200 && ok "stopped at the first round end (10 blocks) with rse < 0.015 (JSON realizations_done, stopped_by target_rse)" || bad "stop rule"
# --stop-round 1: every block end from the second on is a round end
"$PAVEDYN" run "$tmp/fleet.ini" --backend simd --target-rse 0.015 --stop-round 1 --json --quiet --no-figures --out-dir "$tmp/one" > "$tmp/one.json" 2>/dev/null
python3 "$tmp/check.py" "$tmp/one.json" "$tmp/one/small_convergence.csv" 20 && ok "--stop-round 1: the first block end with rse < 0.015" || bad "stop round 1"
python3 - "$tmp/a.json" "$tmp/one.json" <<'PY' && ok "a round of 10 blocks stops later than single blocks (a rule checked less often)" || bad "round sizes"
import json, sys
a, b = (json.load(open(p))["realizations_done"] for p in sys.argv[1:3])
assert a > b, (a, b)
PY
OMP_NUM_THREADS=1 "$PAVEDYN" run "$tmp/fleet.ini" --backend simd --threads 1 --batch 7 --target-rse 0.015 --json --quiet --out-dir "$tmp/b" > "$tmp/b.json" 2>/dev/null
d=0; for f in $(cd "$tmp/a" && ls *.csv); do cmp -s "$tmp/a/$f" "$tmp/b/$f" || { d=1; echo "  $f differs"; }; done
pd_json_same "$tmp/a.json" "$tmp/b.json" batch_size || d=1
[ $d -eq 0 ] && ok "batch 7 / 1 thread: the same stop and outputs" || bad "stop rule depends on batch/threads"
"$PAVEDYN" run "$tmp/fleet.ini" --realizations 100 --backend simd --target-rse 0.0001 --json --quiet --no-figures --out-dir "$tmp/c" > "$tmp/c.json" 2>/dev/null
grep -q '"stopped_by": "count"' "$tmp/c.json" && grep -q '"realizations_done": 100' "$tmp/c.json" && ok "target not reached: stopped_by count after all 100" || bad "unreached target"
for v in 0 1 -0.1 abc; do
  out=$("$PAVEDYN" run "$tmp/fleet.ini" --target-rse "$v" --out-dir "$tmp/x" 2>&1); rc=$?
  [ $rc -eq 2 ] && [ ! -e "$tmp/x" ] && ok "--target-rse $v: exit 2" || bad "--target-rse $v: rc=$rc $out"
done
for v in 0 -3 1.5 x; do
  out=$("$PAVEDYN" run "$tmp/fleet.ini" --target-rse 0.1 --stop-round "$v" --out-dir "$tmp/x" 2>&1); rc=$?
  [ $rc -eq 2 ] && [ ! -e "$tmp/x" ] && ok "--stop-round $v: exit 2" || bad "--stop-round $v: rc=$rc $out"
done
# several pavements: the rule holds when the largest rse over the pavements is below the target
# (docs/batch.md "Stop rule"): with the 16 in pavement (the larger rse here) the run stops at 80 of
# 120, where the first pavement alone (the same file without [pavement.thick]) stops at 40
pd_two_pavements "$tmp/two.ini" 120
head -n -4 "$tmp/two.ini" > "$tmp/first.ini"
grep -q 'thick' "$tmp/first.ini" && bad "first.ini still has the second pavement"
for f in two first; do
  OMP_NUM_THREADS=2 "$PAVEDYN" run "$tmp/$f.ini" --backend simd --target-rse 0.2 --stop-round 2 --json --quiet --no-figures \
    --out-dir "$tmp/p_$f" > "$tmp/p_$f.json" 2>"$tmp/err" || bad "$f pavement(s) with the target: $(cat "$tmp/err")"
done
python3 - "$tmp/p_two.json" "$tmp/p_first.json" "$tmp/p_two/small_convergence.csv" <<'PY' \
  && ok "two pavements: the larger rse drives the stop (80 realizations; the first alone: 40, its rse already below 0.2 there)" \
  || bad "stop rule over the pavements"
import csv, json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["stopped_by"] == "target_rse" and a["realizations_done"] == 80, (a["stopped_by"], a["realizations_done"])
assert b["stopped_by"] == "target_rse" and b["realizations_done"] == 40, (b["stopped_by"], b["realizations_done"])
rows = {int(r["realizations"]): float(r["rse"]) for r in csv.DictReader(open(sys.argv[3]))}
assert rows[40] < 0.2, rows  # the first pavement's trace (STEM_convergence.csv) met the target at 40
assert [p["name"] for p in a["pavements"]] == ["default", "thick"]
PY
pd_done
