#!/usr/bin/env bash
# scripts/mutate.sh — mutation testing of the physics (issue 14): applies a fixed list of small
# mutations (a sign, a factor, a dropped term), one at a time, to a COPY of the source tree, builds
# the gcc Release configuration there and runs the default tests (`ctest -LE slow`, or the subset
# named per mutation) against it. Every mutation must be KILLED (some test fails); the script fails
# when one SURVIVES, when a pattern no longer matches its file exactly once (so a refactor cannot
# silently disable a mutation), when the unmutated copy does not pass, or when a mutant does not build.
#
# usage: scripts/mutate.sh [--check] [--list] [--only NAME[,NAME...]] [--full] [--first] [--jobs N] [--keep]
#   --check   only verify that every pattern occurs exactly once in this tree (seconds; ctest
#             `mutation_patterns`, label unit, runs it on every test run)
#   --list    print the mutations
#   --only    run the named mutations only
#   --full    run `ctest -LE slow` for every mutation instead of its subset (slower)
#   --first   stop each mutant's ctest at its first failing test (faster; the table then names one
#             killer, not every test that fails)
#   --jobs N  build and ctest parallelism (default 2)
#   --keep    keep the temporary copy (its path is printed)
# Run by `bash scripts/test.sh --slow` (ctest `mutation`, label slow) or directly. Documented in
# docs/validation.md ("Mutation testing"), with the list and the results of the last run.
set -euo pipefail
ROOT=${PD_ROOT:-$(cd "$(dirname "$0")/.." && pwd)}
jobs=2; only=""; full=0; first=0; keep=0; mode=run
while [ $# -gt 0 ]; do
  case "$1" in
    --check) mode=check ;;
    --list) mode=list ;;
    --only) only=${2:?--only needs names}; shift ;;
    --full) full=1 ;;
    --first) first=1 ;;
    --jobs) jobs=${2:?--jobs needs a number}; shift ;;
    --keep) keep=1 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "mutate.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

# ---------------------------------------------------------------- the mutations
# m NAME FILE PATTERN REPLACEMENT TESTS
#   PATTERN, REPLACEMENT: literal text (no regular expression), `\n` for a newline; PATTERN must
#   occur exactly once in FILE. TESTS: ctest -R regex of the subset that must kill it.
NAMES=(); FILES=(); PATS=(); REPS=(); SUBS=()
m() { NAMES+=("$1"); FILES+=("$2"); PATS+=("$3"); REPS+=("$4"); SUBS+=("$5"); }
VEH='test_vehicle_|cli_vehicle|batch_fleet_scalar|batch_flops'
# issue 14 item 16: these passed the whole suite before the reference tests were added
m aggregate_max_over_slabs host/vehicle/vehicle_post.c \
  'for (size_t a = 0; a < n_axles; a++) s += P[(i * n_axles + a) * n_stations + k]; /* (3.1) */' \
  '{ double fk = 0.0; for (size_t a = 0; a < n_axles; a++) fk += P[(i * n_axles + a) * n_stations + k]; s = fmax(s, fk * (double)n_slabs); }' \
  "$VEH"
m leaf_reference_mass_x1.2 host/vehicle/vehicle_model.c \
  '    v->leaf_ref_mass[e] = ref_mass;' '    v->leaf_ref_mass[e] = 1.2 * ref_mass;' "$VEH"
m flops_per_tire_spring_x2 host/batch/fleet.c \
  'double tire = na * (4.0 * n + 11.0 + 13.0 * ns);' 'double tire = na * (4.0 * n + 11.0 + 26.0 * ns);' 'batch_'
m tire_stiffness_minus5pct host/vehicle/vehicle_model.c \
  'double d = f0 / (G->tire_stiffness_n_per_m / G->tire_count);' \
  'double d = 1.05 * f0 / (G->tire_stiffness_n_per_m / G->tire_count);' "$VEH"
m tire_stiffness_plus10pct host/vehicle/vehicle_model.c \
  'v->tire_level[a] = f0 / curve_force(v, a, d);' 'v->tire_level[a] = 1.1 * f0 / curve_force(v, a, d);' "$VEH"
m dowel_stiffness_half host/slab/joints.c \
  '        pd_dowel_stiffness(spec, k4);' \
  '        pd_dowel_stiffness(spec, k4);\n        for (int q_ = 0; q_ < 16; q_++) k4[q_] *= 0.5;' 'slab_'
m damper_velocity_prediction_dropped kernels/vehicle_step.h \
  'vp[k][l] = x[(PD_VS_V + k) * xs + l] + hh * x[(PD_VS_A + k) * xs + l];' \
  'vp[k][l] = x[(PD_VS_V + k) * xs + l];' "$VEH"
# caught before issue 14 (kept so that they stay caught)
m tire_force_sign kernels/vehicle_step.h \
  'PD_VEH_LANES qf[k][l] += f[l] * par[(jt + k) * ps + l];' \
  'PD_VEH_LANES qf[k][l] -= f[l] * par[(jt + k) * ps + l];' "$VEH"
m leaf_law_beta_factor kernels/vehicle_leaf.h \
  'pd_exp(-fabs(d - d_prev) * inv_beta)' 'pd_exp(-2.0 * fabs(d - d_prev) * inv_beta)' "$VEH"
m plate_twist_stiffness_factor host/slab/element.c \
  'mat->c[2][2] = ex / (2.0 * (1.0 + mux));' 'mat->c[2][2] = ex / (2.4 * (1.0 + mux));' 'slab_'
m philox_rounds_9 kernels/pd_rng.h \
  'return philox4x32_R(10, ctr, key);' 'return philox4x32_R(9, ctr, key);' 'kat|road_'
m road_psd_level_factor host/road/road_config.c \
  'return s->slope_psd_m / (4.0 * PD_PI * PD_PI * (n * n + nb * nb)) * b;' \
  'return s->slope_psd_m / (3.0 * PD_PI * PD_PI * (n * n + nb * nb)) * b;' 'road_'
m iri_golden_car_k1 host/road/road_internal.h \
  '#define PD_IRI_K1 653.0' '#define PD_IRI_K1 600.0' 'road_'
m fault_ramp_factor host/road/road_synth.c \
  'const double hs = with_faults ? h : 0.0;' 'const double hs = with_faults ? 0.9 * h : 0.0;' 'road_'
m dlc_over_peak host/vehicle/vehicle_post.c \
  'out->dlc = mean != 0.0 ? out->sd_n / mean : NAN;' 'out->dlc = mean != 0.0 ? out->sd_n / out->max_n : NAN;' "$VEH"
m gravity_9.81 host/vehicle/vehicle_internal.h \
  '#define PD_VEH_GRAVITY 9.80665' '#define PD_VEH_GRAVITY 9.81' "$VEH"
m crovetti_exponent host/slab/element.c \
  'return k_pa_per_m * l_m * pow(r, -1.0 / 0.849);' 'return k_pa_per_m * l_m * pow(r, -1.0 / 0.8);' 'slab_'
m coulomb_limit_x2 kernels/vehicle_step.h \
  'pd_real lim = h[l] * par[(fr + PD_VF_TAU) * ps + l];' 'pd_real lim = 2.0 * h[l] * par[(fr + PD_VF_TAU) * ps + l];' "$VEH"
# life performance models (issue 10; docs/life.md "Tests and mutations" lists the 20 tried by hand)
m risc_thickness_exponent host/life/life_models.c 'pow(h, 3.9)' 'pow(h, 3.8)' 'life_'
m earomar_age_term host/life/life_models.c 'jf /= sqrt(1.0 + a)' 'jf /= sqrt(2.0 + a)' 'life_'
m psi_cracking_sign host/life/life_models.c '- 0.09 * sqrt(cp)' '+ 0.09 * sqrt(cp)' 'life_'
m cracked_section_square host/life/life_models.c 'e_mat * lig * lig * lig' 'e_mat * lig * lig' 'life_'

# ---------------------------------------------------------------- helpers
# count occurrences of PATTERN in FILE (literal, \n = newline); with REPLACEMENT, replace it in place
subst() {
  python3 - "$@" <<'PY'
import sys
f, p = sys.argv[1], sys.argv[2].replace('\\n', '\n')
s = open(f).read()
n = s.count(p)
if len(sys.argv) > 3:
    if n != 1:
        sys.exit(3)
    open(f, 'w').write(s.replace(p, sys.argv[3].replace('\\n', '\n')))
print(n)
PY
}

selected() { [ -z "$only" ] && return 0; case ",$only," in *",$1,"*) return 0 ;; *) return 1 ;; esac; }

if [ "$mode" = list ]; then
  for i in "${!NAMES[@]}"; do printf '%-36s %-30s tests: %s\n' "${NAMES[$i]}" "${FILES[$i]}" "${SUBS[$i]}"; done
  exit 0
fi

# every pattern must occur exactly once in its file (one python3 run for the whole list)
args=()
for i in "${!NAMES[@]}"; do args+=("${NAMES[$i]}" "${FILES[$i]}" "${PATS[$i]}"); done
bad=0
python3 - "$ROOT" "$mode" "${args[@]}" <<'PY' || bad=1
import os, sys
root, mode, a = sys.argv[1], sys.argv[2], sys.argv[3:]
bad = 0
for k in range(0, len(a), 3):
    name, f, p = a[k], a[k + 1], a[k + 2].replace('\\n', '\n')
    path = os.path.join(root, f)
    if not os.path.isfile(path):
        print(f"FAIL: {name}: file {f} not found"); bad = 1; continue
    n = open(path).read().count(p)
    if n != 1:
        print(f"FAIL: {name}: pattern occurs {n} times in {f} (must be once): update scripts/mutate.sh"); bad = 1
    elif mode == "check":
        print(f"PASS: {name}: pattern found once in {f}")
sys.exit(bad)
PY
if [ -n "$only" ]; then
  IFS=, read -r -a want <<<"$only"
  for w in "${want[@]}"; do printf '%s\n' "${NAMES[@]}" | grep -qx -- "$w" || { echo "FAIL: --only: no mutation named $w"; bad=1; }; done
fi
[ "$mode" = check ] && { echo "${#NAMES[@]} mutations, patterns $([ $bad = 0 ] && echo OK || echo BROKEN)"; exit $bad; }
[ $bad = 0 ] || exit 1

# ---------------------------------------------------------------- copy, build, baseline
tmp=$(mktemp -d "${TMPDIR:-/tmp}/pavedyn-mutate.XXXXXX")
if [ $keep = 1 ]; then echo "mutate.sh: keeping $tmp"; else trap 'rm -rf "$tmp"' EXIT; fi
src="$tmp/src"; bld="$tmp/build"; mkdir -p "$src"
if git -C "$ROOT" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  # tracked and untracked-but-not-ignored files: the working tree as it is, without build outputs
  (cd "$ROOT" && git ls-files -z -co --exclude-standard | tar --null -T - -cf -) | tar -xf - -C "$src"
else
  (cd "$ROOT" && tar --exclude='./build*' --exclude='./.git' -cf - .) | tar -xf - -C "$src"
fi
export POCL_CACHE_DIR="$bld/pocl-cache"; mkdir -p "$POCL_CACHE_DIR"
echo "== mutate.sh: copy in $src; gcc Release build in $bld (CUDA and benchmarks off)"
cmake -S "$src" -B "$bld" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=gcc -DPAVEDYN_WERROR=ON \
      -DPAVEDYN_USE_CUDA=OFF -DPAVEDYN_BUILD_BENCH=OFF >"$tmp/configure.log" 2>&1 \
  || { cat "$tmp/configure.log"; echo "FAIL: configure"; exit 1; }
t0=$(date +%s)
cmake --build "$bld" -j"$jobs" >"$tmp/build.log" 2>&1 || { tail -30 "$tmp/build.log"; echo "FAIL: baseline build"; exit 1; }
# the pattern check itself would kill every mutant: excluded from the mutant runs
EXCL='^mutation'
if ! ctest --test-dir "$bld" -LE slow -E "$EXCL" -j"$jobs" >"$tmp/baseline.log" 2>&1; then
  grep -E 'Failed|Timeout' "$tmp/baseline.log" || true
  echo "FAIL: the unmutated copy does not pass ctest -LE slow: mutation results would mean nothing"; exit 1
fi
echo "== baseline: build + ctest -LE slow passed in $(( $(date +%s) - t0 )) s"

# ---------------------------------------------------------------- one mutant at a time
printf '\n| mutation | file | result | killed by | s |\n|---|---|---|---|---|\n' >"$tmp/table.md"
survived=0; errors=0; ran=0
for i in "${!NAMES[@]}"; do
  selected "${NAMES[$i]}" || continue
  name=${NAMES[$i]}; file="$src/${FILES[$i]}"; ran=$((ran+1))
  cp -p "$file" "$tmp/orig"
  t1=$(date +%s)
  subst "$file" "${PATS[$i]}" "${REPS[$i]}" >/dev/null
  result=""; killer=""
  if ! cmake --build "$bld" -j"$jobs" >"$tmp/m.log" 2>&1; then
    result="ERROR (does not build)"; errors=$((errors+1)); tail -20 "$tmp/m.log"
  else
    if [ $full = 1 ]; then sel=(-LE slow -E "$EXCL"); else sel=(-LE slow -E "$EXCL" -R "${SUBS[$i]}"); fi
    if [ $first = 1 ]; then sel+=(--stop-on-failure); fi
    if ctest --test-dir "$bld" "${sel[@]}" -j"$jobs" >"$tmp/m.log" 2>&1; then
      result="SURVIVED"; survived=$((survived+1))
    else
      result="killed"
      # every test that failed (ctest's summary: "  NN - name (Failed|Timeout|...)")
      killer=$(sed -n -E 's/^[[:space:]]+[0-9]+ - ([^ ]+) \((Failed|Timeout|SEGFAULT|Subprocess aborted|Child aborted|Exception|ILLEGAL|BUS|OTHER_FAULT|NUMERICAL)[^)]*\).*/\1/p' "$tmp/m.log" | sort -u | tr '\n' ' ')
      [ -n "$killer" ] || { grep -q 'No tests were found' "$tmp/m.log" && { result="ERROR (no test selected)"; errors=$((errors+1)); }; }
    fi
  fi
  cp -p "$tmp/orig" "$file"
  touch "$file"
  dt=$(( $(date +%s) - t1 ))
  printf '%-36s %-10s %s (%d s)\n' "$name" "$result" "$killer" "$dt"
  printf '| %s | %s | %s | %s | %d |\n' "$name" "${FILES[$i]}" "$result" "$killer" "$dt" >>"$tmp/table.md"
done
cat "$tmp/table.md"
echo
echo "$ran mutations: $((ran - survived - errors)) killed, $survived survived, $errors errors ($(( $(date +%s) - t0 )) s in all)"
[ $survived = 0 ] && [ $errors = 0 ]
