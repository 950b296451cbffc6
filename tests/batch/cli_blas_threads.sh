#!/usr/bin/env bash
# pavedyn — results independent of OpenBLAS's thread count (tests, cli; docs/cli.md "Threads").
# `pavedyn run` pins OpenBLAS to one thread (host/cli/main.c): the embedded default study (with its
# pavement: CHOLMOD's supernodal factorization of the damage plan's FE model) under
# OPENBLAS_NUM_THREADS=1 and =2 gives the same results bit for bit (CSV byte for byte, JSON but
# for the timings, HDF5 but for wall_time_s). Without the pin (main at 92bd781) the two differ in
# the last bits of the damage attributes (standard_damage_per_pass, static_principal_max_pa,
# critical_damage_per_pass, ...: CHOLMOD partitions its BLAS calls by the thread count), so this
# test fails when the pin is removed. OpenBLAS caps its threads at the core count: on one core the
# two runs could not differ, so the test is skipped there.
# Environment: PAVEDYN (binary), PD_ROOT (source tree).
. "$PD_ROOT/tests/testutil/cli_test.sh"
pd_need python3 h5diff
[ "$(nproc 2>/dev/null || echo 1)" -ge 2 ] || { echo "SKIP: one core (OpenBLAS cannot run two threads)"; exit 77; }
export OMP_NUM_THREADS=2
for t in 1 2; do
  mkdir -p "$tmp/b$t"
  OPENBLAS_NUM_THREADS=$t "$PAVEDYN" run --realizations 4 --threads 2 --no-figures --json --quiet --out-dir "$tmp/b$t" \
      >"$tmp/b$t.json" 2>"$tmp/b$t.err"; rc=$?
  [ $rc -eq 0 ] && ok "run with OPENBLAS_NUM_THREADS=$t" || bad "run with OPENBLAS_NUM_THREADS=$t: rc=$rc $(cat "$tmp/b$t.err")"
done
grep -q '"damage": {' "$tmp/b1.json" && ok "the run has the damage stage (an FE model)" || bad "no damage key"
pd_same_outputs "$tmp/b1" "$tmp/b2" baseline "$tmp/b1.json" "$tmp/b2.json" \
  "OPENBLAS_NUM_THREADS=1 and =2: identical results" damage_plan_s damage_stage_s
pd_done
