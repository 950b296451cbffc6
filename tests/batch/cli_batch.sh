#!/usr/bin/env bash
# pavedyn — CLI checks of the batch module: `pavedyn check` on study files,
# `pavedyn bench` contract and errors (tests, batch module).
# Environment: PAVEDYN (binary), PD_ROOT (source tree).
set -u
pass=0; fail=0
ok() { echo "PASS: $1"; pass=$((pass+1)); }
bad() { echo "FAIL: $1"; fail=$((fail+1)); }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
printf '[vehicle]\n' > "$tmp/v.ini"
cat > "$tmp/good.ini" <<INI
[study]
seed = 1
realizations = 100
[vehicle.a]
file = v.ini
share = 100 %
[dist.speed]
kind = uniform
min = 35 mph
max = 70 mph
INI
out=$("$PAVEDYN" check "$tmp/good.ini" 2>&1); rc=$?
[ $rc -eq 0 ] && echo "$out" | grep -q "OK (study)" && ok "check accepts a study (relative vehicle path)" || bad "check good study: rc=$rc $out"
sed 's/max = 70 mph/max = 70/' "$tmp/good.ini" > "$tmp/bad.ini"
out=$("$PAVEDYN" check "$tmp/bad.ini" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "bad.ini:10: \[dist.speed\] max" && ok "check: file:line error, exit 2" || bad "check bad: rc=$rc $out"
out=$("$PAVEDYN" check --json "$tmp/good.ini" 2>&1); rc=$?
echo "$out" | grep -q '"kind": "study"' && ok "check --json names the kind" || bad "check --json: $out"

out=$("$PAVEDYN" bench --json --no-damage --seconds 0.05 --dgemm-n 64 --backend scalar,simd 2>&1); rc=$?
[ $rc -eq 0 ] && ok "bench --json runs" || bad "bench rc=$rc $out"
for key in '"dgemm"' '"flops_per_s"' '"openblas_core"' '"backends"' '"rng"' '"philox_blocks_per_s"'; do
  echo "$out" | grep -q "$key" && ok "bench json has $key" || bad "bench json lacks $key"
done
out=$("$PAVEDYN" bench --backend gpu 2>&1); rc=$?
[ $rc -eq 2 ] && ok "bench: unknown backend exit 2" || bad "bench unknown backend rc=$rc"
out=$("$PAVEDYN" bench --frobnicate 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "unknown option" && ok "bench: unknown option" || bad "bench unknown option rc=$rc"
"$PAVEDYN" bench --help | grep -q "usage: pavedyn bench" && ok "bench --help" || bad "bench --help"

# bench: the contract list {name, vehicle, vehicle_steps_per_s, fraction_of_dgemm}
out=$("$PAVEDYN" bench --json --no-damage --seconds 0.01 --dgemm-n 64 --backend scalar 2>&1); rc=$?
n=$(echo "$out" | grep -c '"vehicle_steps_per_s"')
[ $rc -eq 0 ] && [ "$n" -eq 3 ] && ok "bench: 3 vehicle rows for scalar" || bad "bench vehicle rows: rc=$rc n=$n $out"
for key in '"name": "scalar"' '"vehicle": "single"' '"vehicle": "walking_beam"' '"vehicle": "four_spring"' '"fraction_of_dgemm"' '"model_flops_per_step"' '"ratios"' '"simd_over_scalar"'; do
  echo "$out" | grep -q "$key" && ok "bench json has $key" || bad "bench json lacks $key"
done

# check: the default study file
out=$("$PAVEDYN" check "$PD_ROOT/data/studies/baseline.ini" 2>&1); rc=$?
[ $rc -eq 0 ] && echo "$out" | grep -q "OK (study)" && ok "check data/studies/baseline.ini" || bad "check baseline: rc=$rc $out"

# run: a small study with the thesis vehicles
cat > "$tmp/fleet.ini" <<INI
[study]
name = small
seed = 11
realizations = 1000
slabs = 5
slabs_analysed = 1
[vehicle.single]
file = $PD_ROOT/data/vehicles/single.ini
share = 50 %
[vehicle.four_spring]
file = $PD_ROOT/data/vehicles/four_spring.ini
share = 50 %
[dist.speed]
kind = uniform
min = 35 mph
max = 70 mph
INI
mkdir -p "$tmp/out"
out=$("$PAVEDYN" run "$tmp/fleet.ini" --realizations 12 --backend scalar --json --out-dir "$tmp/out" 2>"$tmp/err"); rc=$?
[ $rc -eq 0 ] && ok "run --json exit 0" || bad "run rc=$rc $(cat "$tmp/err")"
echo "$out" | grep -q '"realizations": 12' && ok "run json: realizations" || bad "run json realizations: $out"
echo "$out" | grep -q '"backend": "scalar"' && ok "run json: backend" || bad "run json backend"
echo "$out" | grep -q '"vehicle_types"' && ok "run json: vehicle_types" || bad "run json vehicle_types"
echo "$out" | grep -q '"name": "single"' && echo "$out" | grep -q '"name": "four_spring"' && ok "run json: type names" || bad "run json names"
# dlc_mean: one value per axle (3 for single, 5 for four_spring)
d3=$(echo "$out" | grep '"dlc_mean"' | head -1 | sed 's/.*\[\(.*\)\].*/\1/' | tr -cd ',' | wc -c)
d5=$(echo "$out" | grep '"dlc_mean"' | tail -1 | sed 's/.*\[\(.*\)\].*/\1/' | tr -cd ',' | wc -c)
[ "$d3" -eq 2 ] && [ "$d5" -eq 4 ] && ok "run json: dlc_mean has 3 and 5 values" || bad "run json dlc_mean lengths $d3 $d5"
echo "$out" | grep '"dlc_mean"' | head -1 | grep -qE '\[0\.[0-9]' && ok "run json: DLC values are numbers in (0,1)" || bad "dlc values"
for f in small.h5 small_summary.csv small_aggregate.csv small_dlc.csv small_summary.json small_aggregate.gp small_dlc.gp; do
  [ -s "$tmp/out/$f" ] && ok "run wrote $f" || bad "run did not write $f"
done
# gnuplot is a test dependency (scripts/install-deps.sh): its absence is a failure, not a skip
if command -v gnuplot >/dev/null; then
  [ -s "$tmp/out/small_aggregate.png" ] && [ -s "$tmp/out/small_dlc.png" ] && ok "run: PNG figures" || bad "run: no PNG"
else
  bad "gnuplot not found (scripts/install-deps.sh installs gnuplot-nox): PNG figures not checked"
fi
ls "$tmp/out" | grep -q tmp && bad "run left a temporary file" || ok "run: no temporary files left"
grep -q '"realizations": 12' "$tmp/out/small_summary.json" && ok "summary json file" || bad "summary json file"
[ "$(wc -l < "$tmp/out/small_summary.csv")" -eq 9 ] && ok "summary csv: header + 8 axle rows" || bad "summary csv rows $(wc -l < "$tmp/out/small_summary.csv")"
# same study on simd: identical statistics (bitwise per realization -> identical CSV)
mkdir -p "$tmp/out2"
"$PAVEDYN" run "$tmp/fleet.ini" --realizations 12 --backend simd --batch 5 --quiet --no-figures --out-dir "$tmp/out2" >/dev/null 2>&1; rc=$?
[ $rc -eq 0 ] && cmp -s "$tmp/out/small_summary.csv" "$tmp/out2/small_summary.csv" && ok "run simd (batch 5) = scalar (batch 1000): identical summary CSV" || bad "simd vs scalar summary differs (rc=$rc)"
# the embedded default study, quiet, no terminal
(cd "$tmp/out2" && "$PAVEDYN" run --realizations 6 --no-figures --stem dflt > "$tmp/dflt.txt" 2>&1); rc=$?
[ $rc -eq 0 ] && grep -q "study baseline: 6 realizations" "$tmp/dflt.txt" && [ -s "$tmp/out2/dflt.h5" ] && ok "run with no file: embedded baseline study" || bad "run default: rc=$rc $(cat "$tmp/dflt.txt")"
grep -q "ETA" "$tmp/dflt.txt" && bad "progress bar printed without a terminal" || ok "no progress bar without a terminal"
# errors: bad study file -> file:line, exit 2, nothing written
sed 's/max = 70 mph/max = 70/' "$tmp/fleet.ini" > "$tmp/badfleet.ini"
mkdir -p "$tmp/out3"
out=$("$PAVEDYN" run "$tmp/badfleet.ini" --out-dir "$tmp/out3" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "badfleet.ini:.*\[dist.speed\] max" && ok "run: bad study -> file:line, exit 2" || bad "run bad study: rc=$rc $out"
[ -z "$(ls -A "$tmp/out3")" ] && ok "run: nothing written on input error" || bad "run wrote files on error: $(ls "$tmp/out3")"
out=$("$PAVEDYN" run "$tmp/fleet.ini" --backend gpu 2>&1); rc=$?
[ $rc -eq 2 ] && ok "run: unknown backend exit 2" || bad "run unknown backend rc=$rc"
out=$("$PAVEDYN" run "$tmp/fleet.ini" --frobnicate 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "unknown option" && ok "run: unknown option exit 2" || bad "run unknown option rc=$rc"
out=$("$PAVEDYN" run "$tmp/missing.ini" 2>&1); rc=$?
[ $rc -eq 2 ] && ok "run: missing file exit 2" || bad "run missing file rc=$rc $out"
"$PAVEDYN" run --help | grep -q "usage: pavedyn run" && ok "run --help" || bad "run --help"
# --threads: 1 vs 2 threads on simd give the same bits (identical summary CSV and HDF5-derived CSVs)
mkdir -p "$tmp/t1" "$tmp/t2"
"$PAVEDYN" run "$tmp/fleet.ini" --realizations 20 --backend simd --threads 1 --batch 7 --quiet --no-figures --out-dir "$tmp/t1" >/dev/null 2>&1; rc1=$?
"$PAVEDYN" run "$tmp/fleet.ini" --realizations 20 --backend simd --threads 2 --batch 20 --quiet --no-figures --out-dir "$tmp/t2" >/dev/null 2>&1; rc2=$?
[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && cmp -s "$tmp/t1/small_summary.csv" "$tmp/t2/small_summary.csv" && cmp -s "$tmp/t1/small_aggregate.csv" "$tmp/t2/small_aggregate.csv" \
  && ok "run simd --threads 1 --batch 7 = --threads 2 --batch 20 (identical CSVs)" || bad "threads/batch changed the results (rc=$rc1/$rc2)"
out=$("$PAVEDYN" run "$tmp/fleet.ini" --realizations 2 --backend simd --threads 2 --json --quiet --no-figures --out-dir "$tmp/t2" 2>/dev/null)
echo "$out" | grep -q '"threads": 2' && ok "run json reports --threads" || bad "run json threads: $out"
echo "$out" | grep -q '"batch_size"' && ok "run json reports batch_size" || bad "run json batch_size"
# a backend that cannot run here is an input error (exit 2), never a silent fallback; nothing written
mkdir -p "$tmp/t3"
out=$("$PAVEDYN" run "$tmp/fleet.ini" --realizations 2 --backend cuda --no-figures --out-dir "$tmp/t3" 2>&1); rc=$?
if [ $rc -eq 0 ]; then
  echo "$out" | grep -qi "cuda" && ok "run --backend cuda ran on a CUDA device" || bad "run --backend cuda exit 0 without naming cuda: $out"
else
  [ $rc -eq 2 ] && [ -z "$(ls -A "$tmp/t3")" ] && echo "$out" | grep -qi "cuda" && ok "run --backend cuda unavailable: exit 2, reason, nothing written" || bad "run cuda unavailable: rc=$rc $out"
fi
# option errors: exit 2 with the reason, nothing written
mkdir -p "$tmp/e"
for args in "--threads 0" "--batch 0" "--realizations 0" "--seed -1" "--set nosuch.key=1" "--set study.seed=x"; do
  out=$("$PAVEDYN" run "$tmp/fleet.ini" $args --no-figures --out-dir "$tmp/e" 2>&1); rc=$?
  [ $rc -eq 2 ] && [ -n "$out" ] && [ -z "$(ls -A "$tmp/e")" ] && ok "run $args: exit 2, message, nothing written" || bad "run $args: rc=$rc $out"
done
# bench contract: every backends entry has name, vehicle, vehicle_steps_per_s, fraction_of_dgemm
out=$("$PAVEDYN" bench --json --no-damage --seconds 0.01 --dgemm-n 64 --backend scalar,simd 2>/dev/null)
if ! command -v python3 >/dev/null; then
  bad "python3 not found (scripts/install-deps.sh installs it): bench JSON contract not checked"
else
  echo "$out" | python3 -c '
import json, sys
d = json.load(sys.stdin)
b = d["backends"]
assert len(b) == 6, len(b)
for e in b:
    for k in ("name", "vehicle", "vehicle_steps_per_s", "fraction_of_dgemm", "realizations_per_s_wall"):
        assert k in e, (k, e)
    # positive and finite; no upper bound: with a tiny DGEMM (n = 64, 10 ms) on a loaded
    # machine the reference rate can collapse, and this is a contract check, not a benchmark
    assert e["vehicle_steps_per_s"] > 0 and 0 < e["fraction_of_dgemm"] < float("inf"), e
    assert 0 < e["realizations_per_s_wall"] <= e["realizations_per_s_kernel"], e
    # the fraction uses the mean of the DGEMM rates measured before and after the backends
    ref = d["dgemm"]["flops_per_s_1_thread"] if e["name"] == "scalar" else d["dgemm"]["flops_per_s"]
    assert abs(e["dgemm_reference_flops_per_s"] - ref) <= 1e-9 * ref, (e, ref)
    assert abs(e["fraction_of_dgemm"] - e["vehicle_steps_per_s"] * e["model_flops_per_step"] / ref) <= 1e-9 * e["fraction_of_dgemm"], e
assert sorted({e["name"] for e in b}) == ["scalar", "simd"]
# kernel CPU time (scalar, simd: the CPU time of each thread inside the kernel calls): the same steps
# over it, and no more than the wall time of the threads inside the kernel (a thread runs at most all the time)
thr = {r["name"]: r["threads"] for r in d["rng"]}
for e in b:
    steps = e["vehicle_steps_per_s"] * e["kernel_seconds"]
    assert e["kernel_cpu_seconds"] > 0, e
    assert abs(e["vehicle_steps_per_cpu_s"] * e["kernel_cpu_seconds"] - steps) <= 1e-9 * steps, e
    assert e["kernel_cpu_seconds"] <= thr[e["name"]] * e["kernel_seconds"] * (1 + 1e-6) + 1e-5, (e, thr)
assert all("opencl_over_simd_cpu" in r for r in d["ratios"]), d["ratios"]
for k in ("dgemm_gflops_before", "dgemm_gflops_after"):
    assert d[k] > 0, (k, d)
g = d["dgemm"]
assert abs(g["flops_per_s"] - 0.5 * (g["flops_per_s_before"] + g["flops_per_s_after"])) <= 1e-9 * g["flops_per_s"], g
assert abs(g["flops_per_s_before"] - 1e9 * d["dgemm_gflops_before"]) <= 1e-6 * g["flops_per_s_before"], g
assert abs(g["flops_per_s_after"] - 1e9 * d["dgemm_gflops_after"]) <= 1e-6 * g["flops_per_s_after"], g
' && ok "bench json: every backends entry has the contract keys with positive rates; DGEMM before/after, their mean is the reference; kernel CPU time within the threads' kernel wall time" || bad "bench json contract: $out"
fi
# progress bar with rate and ETA on a terminal (a pseudo-terminal from script(1)); quiet with --quiet
if command -v script >/dev/null; then
  mkdir -p "$tmp/tty"
  script -qec "\"$PAVEDYN\" run \"$tmp/fleet.ini\" --realizations 16 --batch 8 --backend simd --no-figures --out-dir \"$tmp/tty\"" /dev/null > "$tmp/tty.txt" 2>&1; rc=$?
  [ $rc -eq 0 ] && grep -q "100% 16/16" "$tmp/tty.txt" && grep -q "realizations/s" "$tmp/tty.txt" && grep -q "ETA" "$tmp/tty.txt" \
    && ok "progress bar with rate and ETA on a terminal" || bad "no progress bar on a terminal: rc=$rc $(cat -v "$tmp/tty.txt" | head -3)"
  script -qec "\"$PAVEDYN\" run \"$tmp/fleet.ini\" --realizations 16 --batch 8 --backend simd --quiet --no-figures --out-dir \"$tmp/tty\"" /dev/null > "$tmp/tty2.txt" 2>&1
  grep -q "ETA" "$tmp/tty2.txt" && bad "progress bar despite --quiet" || ok "--quiet: no progress bar on a terminal"
else
  bad "script(1) not found (util-linux, installed by scripts/install-deps.sh): terminal progress bar not checked"
fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
