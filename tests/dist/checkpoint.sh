#!/usr/bin/env bash
# pavedyn — `pavedyn run --checkpoint FILE` / `--resume FILE` (tests, issue 11): a run killed with
# SIGKILL mid-way and resumed from its checkpoint writes exactly the outputs of an uninterrupted run
# (CSV cmp, JSON but timings, h5diff), also when resumed twice and through a checkpoint of another
# name; the checkpoint FILE holds the accumulators and the index of its row files, each interval's
# rows are written once into FILE.rows.A-B and never rewritten, and FILE stays bounded while the run
# grows; a kill during or after an interval's row file leaves a resumable state whose stale files
# are removed; a checkpoint of another study (seed, realizations) or another build, a file that is
# no checkpoint, and a checkpoint whose row files are missing, truncated, of another range, edited
# or not covering [0, next) are refused with exit 2, the file named, and nothing written; the
# finished run removes FILE and its row files.
# Environment: PAVEDYN, PD_ROOT. Skips (77) without h5diff or python3.
. "$PD_ROOT/tests/testutil/cli_test.sh"
pd_need h5diff python3 md5sum
export OMP_NUM_THREADS=2
pd_small_fleet "$tmp/fleet.ini" 400 20
run() { "$PAVEDYN" run "$tmp/fleet.ini" --backend simd --batch 20 --quiet "$@"; }
run --json --out-dir "$tmp/full" > "$tmp/full.json" 2>"$tmp/err" || bad "uninterrupted run: $(cat "$tmp/err")"
# alive PID: the process runs or is stopped (not ended; a zombie is ended: it waits for `wait`)
alive() { local st; st=$(sed 's/.*) //' /proc/$1/stat 2>/dev/null | cut -d' ' -f1); [ -n "$st" ] && [ "$st" != Z ]; }
ck_next() { h5dump -a /next "$1" 2>/dev/null | sed -n 's/.*(0): \([0-9]*\).*/\1/p'; }
# the row files a checkpoint lists, in index order
ck_rows() { h5dump -d /row_files "$1" 2>/dev/null | grep -o '[^ "]*\.rows\.[0-9]*-[0-9]*' ; }
# watch CK MIN LOG ARGS...: runs `pavedyn run ARGS --checkpoint CK` in the background and watches it
# on a condition, not on a time: the run is paused (SIGSTOP) while its checkpoint is read, so it
# cannot finish or write another one meanwhile. Each distinct checkpoint seen adds a line
# "NEXT CK_BYTES ROWFILE_BYTES" to LOG, and every row file is fingerprinted (md5) when first seen
# and compared at every later look (LOG.changed names one that changed). The run is killed
# (SIGKILL) as soon as the checkpoint names a block boundary in [MIN, 400); MIN 400: never. Status 0
# when it was killed, 1 when it ended.
watch() {
  local ck=$1 min=$2 log=$3; shift 3
  "$PAVEDYN" run "$tmp/fleet.ini" --backend simd --batch 20 --quiet --checkpoint "$ck" "$@" > /dev/null 2>&1 &
  local pid=$! last= n i f killed=1
  : > "$log"; : > "$log.md5"
  for i in $(seq 1 6000); do
    alive $pid && kill -STOP $pid 2>/dev/null || break   # the run ended
    if [ -s "$ck" ]; then
      n=$(ck_next "$ck")
      if [ -n "$n" ] && [ "$n" != "$last" ]; then
        last=$n
        echo "$n $(stat -c %s "$ck") $(ls "$ck".rows.* 2>/dev/null | grep -v '\.tmp\.' | xargs -r cat | wc -c)" >> "$log"
        for f in "$ck".rows.[0-9]*-[0-9]*; do
          case $f in *.tmp.*) continue;; esac
          [ -e "$f" ] || continue
          grep -q " $f\$" "$log.md5" || md5sum "$f" >> "$log.md5"
        done
        md5sum --quiet -c "$log.md5" > /dev/null 2>&1 || echo "row files changed at next=$n" >> "$log.changed"
        if [ "$n" -ge "$min" ] && [ "$n" -lt 400 ]; then kill -9 $pid; killed=0; break; fi
      fi
    fi
    kill -CONT $pid 2>/dev/null
    sleep 0.02
  done
  wait $pid 2>/dev/null
  return $killed
}
# the first kill: as soon as a checkpoint names a block strictly inside (0, 400); a run that ends
# before such a checkpoint was seen (a very fast machine) is tried again with a shorter period
for every in 0.2 0.05 0.01; do
  rm -rf "$tmp"/ck.h5* "$tmp/out"
  watch "$tmp/ck.h5" 1 "$tmp/w1" --checkpoint-every $every --out-dir "$tmp/out" && break
  echo "note: the run ended before a checkpoint inside (0, 400) was seen (checkpoint every $every s); again"
done
nxt=$(ck_next "$tmp/ck.h5")
[ -n "$nxt" ] && [ "$nxt" -gt 0 ] && [ "$nxt" -lt 400 ] && [ $((nxt % 20)) -eq 0 ] && [ ! -e "$tmp/out/small.h5" ] \
  && ok "killed mid-way (SIGKILL) with a checkpoint at realization $nxt (a block boundary), no output committed" \
  || bad "checkpoint before the kill: next=$nxt $(ls "$tmp/out" 2>&1)"
# Atomicity: ck.h5 itself is always a complete checkpoint (its /next was read above, and the resume
# below uses it). Beside it: its lock, its row files, and temporaries only where the SIGKILL landed
# in the middle of a write (SIGKILL cannot be caught): never a second final file of another name.
left=$(ls "$tmp" | grep 'ck\.h5' | grep -v -e '^ck\.h5$' -e '^ck\.h5\.lock$' -e '^ck\.h5\.rows\.[0-9]*-[0-9]*$' \
  -e '^ck\.h5\.tmp\.[0-9]*$' -e '^ck\.h5\.rows\.[0-9]*-[0-9]*\.tmp\.[0-9]*$' || true)
[ -z "$left" ] && ok "checkpoint written atomically (ck.h5 complete; beside it its lock, row files, temporaries of an interrupted write)" \
  || bad "checkpoint: unexpected file(s) beside ck.h5: $left"
# the index: the row files cover [0, next) in order, each once, every one present
python3 - "$tmp" "$nxt" <<'PY' > "$tmp/idx.txt" && ok "ck.h5 /row_files: row files cover [0, $nxt) in order, each present" || bad "row file index: $(cat "$tmp/idx.txt")"
import os, re, subprocess, sys
d, nxt = sys.argv[1], int(sys.argv[2])
out = subprocess.run(["h5dump", "-d", "/row_files", os.path.join(d, "ck.h5")], capture_output=True, text=True).stdout
lines = re.findall(r"(\d+) (\d+) (\d+) ([0-9a-f]{16}) (ck\.h5\.rows\.\d+-\d+)", out)
at = 0
for a, b, n, h, name in lines:
    assert int(a) == at and int(b) > int(a) and name == "ck.h5.rows.%s-%s" % (a, b), (a, b, name)
    assert os.path.exists(os.path.join(d, name)), name
    at = int(b)
assert at == nxt and lines, (at, nxt)
print(len(lines), "row files")
PY
# the state of a kill between an interval's row file and the checkpoint that lists it: a complete
# row file ck.h5.rows.NEXT-M that ck.h5 does not list (here with the wrong content: a copy of the
# first interval's), and the temporary of a row file whose write a kill interrupted (dead process)
r0=$(ck_rows "$tmp/ck.h5" | head -1)
cp "$tmp/$r0" "$tmp/ck.h5.rows.$nxt-$((nxt + 20))"
head -c 1000 "$tmp/$r0" > "$tmp/ck.h5.rows.$nxt-$((nxt + 40)).tmp.999999"
mkdir -p "$tmp/save"; cp -p "$tmp"/ck.h5* "$tmp/save/"
# resume twice: from ck.h5 into a checkpoint of another name ck2.h5 (its index lists ck.h5's row
# files too), killed again later; then from ck2.h5 to the end
for every in 0.2 0.05 0.01; do
  rm -rf "$tmp"/ck2.h5* "$tmp/out"; cp -p "$tmp"/save/ck.h5* "$tmp/"
  watch "$tmp/ck2.h5" $((nxt + 20)) "$tmp/w2" --resume "$tmp/ck.h5" --checkpoint-every $every --out-dir "$tmp/out" && break
  echo "note: the resumed run ended before a checkpoint past $((nxt + 20)) was seen; again"
done
nx2=$(ck_next "$tmp/ck2.h5")
[ -n "$nx2" ] && [ "$nx2" -gt "$nxt" ] && [ "$nx2" -lt 400 ] && [ ! -e "$tmp/out/small.h5" ] \
  && ok "resumed run killed again (SIGKILL) with a checkpoint ck2.h5 at realization $nx2" || bad "second kill: next=$nx2"
mkdir -p "$tmp/save2"; cp -p "$tmp"/ck.h5* "$tmp"/ck2.h5* "$tmp/save2/"
rows2=$(ck_rows "$tmp/ck2.h5" | tr '\n' ' ')
echo "$rows2" | grep -q "^ck\.h5\.rows.* ck2\.h5\.rows" && ok "ck2.h5 lists ck.h5's row files, then its own: $rows2" || bad "ck2.h5 row files: $rows2"
run --json --resume "$tmp/ck2.h5" --checkpoint "$tmp/ck2.h5" --checkpoint-every 0.05 --out-dir "$tmp/out" > "$tmp/res.json" 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok "second resume exit 0" || bad "second resume rc=$rc $(cat "$tmp/err")"
pd_same_outputs "$tmp/full" "$tmp/out" small "$tmp/full.json" "$tmp/res.json" "resumed twice (ck.h5 -> ck2.h5 -> end) = the uninterrupted run (CSV, JSON, HDF5)"
ls "$tmp/out" | grep -q '\.tmp\.' && bad "temporaries of the killed runs left" || ok "the killed runs' temporaries removed"
[ -z "$(ls "$tmp" | grep '^ck2\.h5' | grep -v '^ck2\.h5\.lock$')" ] && [ -s "$tmp/ck.h5" ] && [ -s "$tmp/$r0" ] \
  && ok "the finished run removed ck2.h5 and its row files, kept ck.h5 and its row files (another checkpoint)" \
  || bad "after the run: $(ls "$tmp" | grep ck)"
[ -e "$tmp/ck.h5.rows.$nxt-$((nxt + 20))" ] && ok "the stale row files of ck.h5 are left to the runs that checkpoint into ck.h5" || bad "ck.h5's stale files removed by a run into ck2.h5"
# a resume without --checkpoint leaves its checkpoint as it was
run --json --resume "$tmp/ck.h5" --out-dir "$tmp/out1" > "$tmp/res1.json" 2>"$tmp/err" || bad "resume from ck.h5: $(cat "$tmp/err")"
pd_same_outputs "$tmp/full" "$tmp/out1" small "$tmp/full.json" "$tmp/res1.json" "resumed once from ck.h5 = the uninterrupted run (CSV, JSON, HDF5)"
[ -s "$tmp/ck.h5" ] && [ -s "$tmp/$r0" ] && ok "--resume without --checkpoint leaves the checkpoint and its row files" || bad "--resume removed its checkpoint"
# resumed into the same checkpoint: the stale files of the killed interval (an unlisted row file with
# another interval's content, a dead process's temporary) are removed first, the outputs are the same,
# and the finished run removes ck.h5 and its row files
rm -rf "$tmp/out1"
run --json --resume "$tmp/ck.h5" --checkpoint "$tmp/ck.h5" --checkpoint-every 0.05 --out-dir "$tmp/out1" > "$tmp/res1.json" 2>"$tmp/err" \
  || bad "resume into ck.h5: $(cat "$tmp/err")"
grep -q "removed 2 stale row file(s)" "$tmp/err" && [ ! -e "$tmp/ck.h5.rows.$nxt-$((nxt + 40)).tmp.999999" ] \
  && ok "stale row files of a killed interval removed (2: reported)" || bad "stale row files: $(cat "$tmp/err") $(ls "$tmp" | grep ck)"
pd_same_outputs "$tmp/full" "$tmp/out1" small "$tmp/full.json" "$tmp/res1.json" "resumed into the same checkpoint = the uninterrupted run (CSV, JSON, HDF5)"
[ -z "$(ls "$tmp" | grep '^ck\.h5' | grep -v '^ck\.h5\.lock$')" ] && ok "the finished run removed ck.h5 and its row files" || bad "left: $(ls "$tmp" | grep ck)"
# Bounded cost: a run checkpointing after every block, watched to the end. The checkpoint holds the
# accumulators alone: it grows only as the sparse histograms gain bins (here about 600 B per
# realization, bounded by the histograms' sizes), not by the rows (about 980 B per realization in the
# row files); the old checkpoint that rewrote every row grew by both. Every row file is written once
# and holds its interval's rows alone (the row files' bytes per realization stay the same).
watch "$tmp/ckw.h5" 400 "$tmp/wb" --checkpoint-every 0.001 --out-dir "$tmp/outb" --no-figures
python3 - "$tmp/wb" <<'PY' > "$tmp/wb.txt" && ok "checkpoint size bounded: $(cat "$tmp/wb.txt")" || bad "checkpoint size: $(cat "$tmp/wb.txt") $(cat "$tmp/wb")"
import sys
rows = [tuple(map(int, l.split())) for l in open(sys.argv[1]) if l.strip()]
lo = [r for r in rows if r[0] <= 120]
hi = [r for r in rows if r[0] >= 300]
assert lo and hi, "too few checkpoints seen (%d)" % len(rows)
(n1, c1, r1), (n2, c2, r2) = lo[0], hi[-1]
assert r2 > r1 > 0, "no row files"
grow, rowgrow = c2 - c1, r2 - r1
print("ck %d B at %d, %d B at %d: +%d B while the row files grew by %d B (%.2f)" % (c1, n1, c2, n2, grow, rowgrow, grow / rowgrow))
assert grow < 0.8 * rowgrow
# each interval's rows once: the row files grow in proportion to the realizations they hold
assert r2 / n2 <= 1.1 * r1 / n1, "row files of %d B per realization at %d, %d at %d" % (r1 / n1, n1, r2 / n2, n2)
PY
[ ! -s "$tmp/wb.changed" ] && [ -s "$tmp/wb.md5" ] && ok "every row file written once (md5 unchanged while the run went on: $(wc -l < "$tmp/wb.md5") files)" \
  || bad "row files rewritten: $(cat "$tmp/wb.changed" 2>/dev/null)"
[ -z "$(ls "$tmp" | grep '^ckw\.h5' | grep -v '^ckw\.h5\.lock$')" ] && cmp -s "$tmp/full/small_dlc.csv" "$tmp/outb/small_dlc.csv" \
  && ok "the finished run removed its checkpoint and row files; outputs = the uninterrupted run's" || bad "after the watched run: $(ls "$tmp" | grep ckw)"
# refusals
nx=0
refuse() { # WHAT PATTERN ARGS...
  local what=$1 pat=$2; shift 2
  nx=$((nx+1))
  out=$(run "$@" --out-dir "$tmp/x$nx" 2>&1); rc=$?
  [ $rc -eq 2 ] && echo "$out" | grep -q "$pat" && [ ! -e "$tmp/x$nx" ] && ok "resume refuses $what (exit 2, nothing written)" || bad "resume $what: rc=$rc $out"
}
refuse "a checkpoint of another study (seed)" "another study\|has seed" --resume "$tmp/save2/ck2.h5" --seed 12
refuse "a checkpoint of another study (realizations)" "another study" --resume "$tmp/save2/ck2.h5" --realizations 500
"$PAVEDYN" run "$tmp/fleet.ini" --backend simd --quiet --shard 1/2 --out-dir "$tmp/sh" >/dev/null 2>&1
refuse "a shard file" "not a checkpoint" --resume "$tmp/sh/small_shard_1_of_2.h5"
refuse "a file that is no partial results" "not a pavedyn partial results file" --resume "$tmp/full/small.h5"
# another build: the build id inside the stored bytes changed (the dataset is stored contiguously)
python3 - "$tmp/save2/ck2.h5" "$tmp/ckb.h5" <<'PY'
import sys
d = bytearray(open(sys.argv[1], "rb").read())
i = d.find(b"PDPARTL1")
assert i >= 0
d[i + 16] ^= 0x01  # first character of the build id
open(sys.argv[2], "wb").write(d)
PY
refuse "a checkpoint of another build" "written by pavedyn build" --resume "$tmp/ckb.h5"
# the row files of the checkpoint ck2.h5 of the second kill (ck.h5's, then its own), each broken in
# one way in a copy of its saved state: refused before anything is written, the row file named
set -- $rows2; ra=$1; rb=$2
ra_r=$(echo "$ra" | sed 's/.*rows\.\([0-9]*\)-\([0-9]*\)/\1, \2/'); rb_r=$(echo "$rb" | sed 's/.*rows\.\([0-9]*\)-\([0-9]*\)/\1, \2/')
rowcase() { # WHAT PATTERN MUTATION...
  local what=$1 pat=$2; shift 2
  rm -rf "$tmp/m"; mkdir -p "$tmp/m"
  cp -p "$tmp"/save2/ck2.h5 $(for f in $rows2; do echo "$tmp/save2/$f"; done) "$tmp/m/"
  (cd "$tmp/m" && eval "$@")
  refuse "$what" "$pat" --resume "$tmp/m/ck2.h5"
}
rowcase "a checkpoint whose row file is missing" "row file .*$ra.*No such file" rm $ra
rowcase "a checkpoint whose row file is truncated" "row file .*$rb" truncate -s 9000 $rb
rowcase "row files of another range (two swapped)" "$ra holds realizations \\[$rb_r), the checkpoint lists it for \\[$ra_r)" \
  "mv $ra x && mv $rb $ra && mv x $rb"
# one byte of the rows changed inside a valid HDF5 file: only the recorded hash sees it
rowcase "a row file whose content changed" "$rb: its content differs from the checkpoint's record" \
  "python3 -c \"d = bytearray(open('$rb', 'rb').read()); i = d.find(b'PDPARTL1'); assert i >= 0; d[i + 3000] ^= 0x10; open('$rb', 'wb').write(d)\""
# the index edited (its first entry starts at 1): its row files leave [0, 1) out
rowcase "an index of row files with a gap" "row files leave out realizations \\[0, 1)" \
  "python3 -c \"import re; d = bytearray(open('ck2.h5', 'rb').read()); m = re.search(rb'0 [0-9]+ [0-9]+ [0-9a-f]{16} ck[.]h5[.]rows[.]0-', d); assert m; d[m.start()] = ord('1'); open('ck2.h5', 'wb').write(d)\""
refuse "a row file given as the checkpoint" "a checkpoint_rows, not a checkpoint" --resume "$tmp/save2/$ra"
# a directory where FILE would go: refused before anything runs (it would fail only at the first rename)
mkdir -p "$tmp/ckdir"
out=$(run --checkpoint "$tmp/ckdir" --out-dir "$tmp/xdir" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "a directory, not a file" && [ -z "$(ls "$tmp/xdir" 2>/dev/null | grep -v lock)" ] &&
  ok "--checkpoint DIR refused (exit 2, no outputs)" || bad "--checkpoint DIR: rc=$rc $out"
# one process checkpoints into a FILE at a time (FILE.lock): a second run is refused (exit 1)
"$PAVEDYN" run "$tmp/fleet.ini" --backend simd --batch 20 --quiet --checkpoint "$tmp/ckl.h5" --checkpoint-every 0.01 \
  --out-dir "$tmp/l1" > /dev/null 2>&1 &
pid=$!
for i in $(seq 1 600); do [ -s "$tmp/ckl.h5" ] && break; alive $pid || break; sleep 0.05; done
kill -STOP $pid 2>/dev/null
out=$(run --checkpoint "$tmp/ckl.h5" --out-dir "$tmp/l2" 2>&1); rc=$?
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
[ $rc -eq 1 ] && echo "$out" | grep -q "another running process checkpoints into it" && [ ! -e "$tmp/l2/small.h5" ] \
  && ok "a second run checkpointing into the same file is refused (exit 1)" || bad "checkpoint lock: rc=$rc $out"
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
