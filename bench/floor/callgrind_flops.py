#!/usr/bin/env python3
"""Executed floating-point operations of a function tree, from a callgrind instruction-level profile
(bench/floor; issue 11's floor, a cross-check of bench_floor's counted kernel).

usage: callgrind_flops.py BINARY CALLGRIND_OUT

CALLGRIND_OUT from
  valgrind --tool=callgrind --dump-instr=yes --compress-pos=no --compress-strings=no \
           --toggle-collect='pd_cpu_veh_block_*' BINARY ...
Every executed instruction's count (Ir) is matched to its disassembly (objdump -d BINARY) and the
vector and scalar double-precision arithmetic is summed per class, in flops (ymm = 4 doubles,
xmm packed = 2, scalar sd = 1): mul, add (add + sub), div, sqrt, fma (must be 0: -ffp-contract=off),
and the other FP instructions (max/min, compares, blends, logic, round, conversions) in instructions.
"""
import re
import subprocess
import sys
from collections import defaultdict


def disassemble(binary):
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", binary], capture_output=True, text=True,
                         check=True).stdout
    ins = {}
    syms = {}
    cur = None
    for line in out.splitlines():
        m = re.match(r"^([0-9a-f]+) <(.+)>:$", line)
        if m:
            cur = m.group(2)
            syms[cur] = int(m.group(1), 16)
            continue
        m = re.match(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if m:
            ins[int(m.group(1), 16)] = (m.group(2), m.group(3), cur)
    return ins, syms


def parse_callgrind(path):
    """self Ir per (function, address), calls' inclusive lines skipped"""
    cost = defaultdict(int)
    fn = None
    ob = None
    skip_next = False
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("ob="):
                ob = line[3:]
                continue
            if line.startswith("fn="):
                fn = line[3:]
                continue
            if line.startswith("calls="):
                skip_next = True
                continue
            m = re.match(r"^(0x[0-9a-f]+)((\s+\d+)+)\s*$", line)
            if m:
                if skip_next:
                    skip_next = False
                    continue
                # positions "instr line": the last number is the Ir of the instruction
                cost[(ob, fn, int(m.group(1), 16))] += int(m.group(2).split()[-1])
    return cost


def width(mn, ops):
    if mn.endswith("sd") or mn.endswith("ss"):
        return 1
    return 4 if "ymm" in ops else 2


def classify(mn):
    base = mn[1:] if mn.startswith("v") else mn
    if re.match(r"f(n)?m(add|sub)", base):
        return "fma"
    if re.match(r"mul(p|s)d$", base):
        return "mul"
    if re.match(r"(add|sub)(p|s)d$", base):
        return "add"
    if re.match(r"div(p|s)d$", base):
        return "div"
    if re.match(r"sqrt(p|s)d$", base):
        return "sqrt"
    if re.match(r"(max|min|cmp\w*|blendv?|and|andn|or|xor|round|cvt\w*|ucomi|comi)(p|s)d$", base) or \
            base.startswith("cvt") or base.startswith("round"):
        return "other"
    return None


def main():
    binary, prof = sys.argv[1], sys.argv[2]
    ins, syms = disassemble(binary)
    cost = parse_callgrind(prof)
    # callgrind gives the object's own (link-time) addresses for a PIE: no offset
    off = 0
    tot = defaultdict(float)
    ir = 0
    unknown = 0
    byfn = defaultdict(lambda: defaultdict(float))
    import os
    for (ob, fn, addr), c in cost.items():
        ir += c
        a = addr - off
        if not ob or os.path.realpath(ob) != os.path.realpath(binary) or a not in ins:
            unknown += c
            continue
        mn, ops, owner = ins[a]
        k = classify(mn)
        if k is None:
            continue
        n = c * (1 if k == "other" else width(mn, ops))
        tot[k] += n
        byfn[owner][k] += n
    print("instructions executed (Ir): %d (%d outside the binary's text, e.g. libm)" % (ir, unknown))
    for k in ("mul", "add", "div", "sqrt", "fma", "other"):
        print("%-6s %.6g%s" % (k, tot[k], " (instructions)" if k == "other" else " flop"))
    for owner, d in sorted(byfn.items(), key=lambda kv: -sum(kv[1].values())):
        print("  %-32s " % owner + " ".join("%s=%.4g" % (k, d[k]) for k in ("mul", "add", "div", "sqrt", "fma", "other")))
    print("CALLGRIND mul=%.6g add=%.6g div=%.6g sqrt=%.6g fma=%.6g other=%.6g ir=%d" %
          (tot["mul"], tot["add"], tot["div"], tot["sqrt"], tot["fma"], tot["other"], ir))


if __name__ == "__main__":
    main()
