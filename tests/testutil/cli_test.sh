# pavedyn tests — shared preamble and checks of the CLI script tests (sourced, not run:
# `. "$PD_ROOT/tests/testutil/cli_test.sh"`; tests/dist/*.sh, tests/batch/cli_damage.sh).
#
#   pd_need TOOL...              exit 77 (skip) unless every TOOL is on PATH
#   ok WHAT / bad WHAT           count and print a PASS / FAIL line
#   pd_done                      print the counts; the script's status (0 when nothing failed)
#   $tmp                         a fresh directory, removed when the script exits
#   pd_small_fleet FILE [REALIZATIONS] [STATS_BLOCK]
#                                the small two-type fleet study of these tests (default 70, 20)
#   pd_coarse_pavement FILE [THICKNESS]
#                                a coarse copy of the baseline pavement (12 in mesh: a cheap plan;
#                                slab thickness default 14 in)
#   pd_two_pavements FILE [REALIZATIONS] [STATS_BLOCK]
#                                the small fleet with a damage stage on two pavements (issue 11):
#                                [pavement] (14 in) and [pavement.thick] (16 in, [damage.thick] with
#                                the same 21 degF top-bottom difference); pavement files beside FILE
#                                (default 47 realizations, blocks of 10: the last block partial)
#   pd_json_same A B [KEY...]    the two JSON files agree but for the timings, the host's
#                                threads/lanes/device text, the file paths and the extra KEYs
#   pd_same_outputs DIR_A DIR_B STEM JSON_A JSON_B WHAT [KEY...]
#                                one PASS / FAIL line: every CSV of DIR_A byte for byte in DIR_B,
#                                the JSON (pd_json_same with the KEYs), and STEM.h5 by h5diff but
#                                for the root attributes wall_time_s and device, with the same
#                                objects (h5ls -r: h5diff is silent about an object only one has)
# Environment: PAVEDYN (binary), PD_ROOT (source tree), as ctest sets them.
set -u
pass=0; fail=0
ok() { echo "PASS: $1"; pass=$((pass+1)); }
bad() { echo "FAIL: $1"; fail=$((fail+1)); }
pd_need() {
  local t
  for t in "$@"; do command -v "$t" >/dev/null || { echo "SKIP: $t not found"; exit 77; }; done
}
pd_done() {
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

pd_small_fleet() {
  cat > "$1" <<INI
[study]
name = small
seed = 11
realizations = ${2:-70}
slabs = 5
slabs_analysed = 1
stats_block = ${3:-20}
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
}

pd_coarse_pavement() {
  cat > "$1" <<INI
[pavement]
slabs = 3
slab_length = 30 ft
node_spacing = 12 in
subgrade_k = 200 pci
[concrete]
thickness = ${2:-14 in}
modulus = 4e6 psi
poisson = 0.15
modulus_of_rupture = 650 psi
[lane]
width = 12 ft
INI
}

pd_two_pavements() {
  local d
  d=$(dirname "$1")
  pd_coarse_pavement "$d/pav2_14in.ini"
  pd_coarse_pavement "$d/pav2_16in.ini" "16 in"
  pd_small_fleet "$1" "${2:-47}" "${3:-10}"
  sed -i -e 's/^slabs = 5$/slabs = 7/' -e 's/^slabs_analysed = 1$/slabs_analysed = 3/' "$1"
  cat >> "$1" <<INI
[pavement]
file = pav2_14in.ini
[damage]
fatigue = zmd
wander_offsets = 5
[pavement.thick]
file = pav2_16in.ini
[damage.thick]
gradient = 1.3125 degF/in
INI
}

pd_json_same() {
  python3 - "$@" <<'PY'
import json, sys
# timings, the host's threads/lanes/device text and the file paths differ by construction
drop = {"wall_time_s", "realizations_per_s", "vehicle_steps_per_s", "model_flops_per_s", "threads", "lanes",
        "device", "backend_device", "damage_stage_s", "damage_plan_s", "files"} | set(sys.argv[3:])
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for k in drop: a.pop(k, None); b.pop(k, None)
sys.exit(0 if a == b else 1)
PY
}

pd_same_outputs() {
  local a=$1 b=$2 stem=$3 ja=$4 jb=$5 what=$6 d=0 f
  shift 6
  for f in $(cd "$a" && ls *.csv); do cmp -s "$a/$f" "$b/$f" || { d=1; echo "  $f differs"; }; done
  pd_json_same "$ja" "$jb" "$@" || { d=1; echo "  json differs"; }
  h5diff "$a/$stem.h5" "$b/$stem.h5" > "$tmp/h5d" 2>&1
  grep -v -e 'wall_time_s of' -e 'device of' -e 'differences found' "$tmp/h5d" | grep -q . && { d=1; head -5 "$tmp/h5d"; }
  # h5diff says nothing of an object only one file has: the same objects and shapes in both
  cmp -s <(h5ls -r "$a/$stem.h5" 2>&1) <(h5ls -r "$b/$stem.h5" 2>&1) || { d=1; echo "  $stem.h5: other objects"; }
  [ $d -eq 0 ] && ok "$what" || bad "$what"
}
