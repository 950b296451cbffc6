#!/usr/bin/env python3
"""Issue 11's floor: the time of N vehicle passes of the default study at 100 % of the measured rates
(bench/floor; the numbers of bench/RESULTS.md, section "floor").

usage: floor.py COUNT_OUT HOST_OUT DAMAGE_OUT RATES_OUT... [--passes N] [--damage-flops F]

COUNT_OUT: `bench_floor count N` (its COUNT lines: executed operations per pass by vehicle type);
HOST_OUT: `bench_floor host N` (road synthesis and host-side CPU per realization; several files
  separated by commas: the smallest of each time);
DAMAGE_OUT: `bench_damage N` (damage stage CPU per realization and counted flops);
RATES_OUT: one or more `bench_floor rates` outputs (RATES lines); the best per-CPU-second rate of
each kernel over them is used (the most favourable: the floor stays a lower bound).
The passes are weighted as the count run drew them (the study's 30/30/40 mix).
"""
import re
import sys


def kv(line):
    return {k: v for k, v in re.findall(r"(\w+)=(\S+)", line)}


def main():
    args = [a for a in sys.argv[1:]]
    passes = 1e5
    dmg_flops = None
    if "--passes" in args:
        i = args.index("--passes")
        passes = float(args[i + 1])
        del args[i:i + 2]
    if "--damage-flops" in args:
        i = args.index("--damage-flops")
        dmg_flops = float(args[i + 1])
        del args[i:i + 2]
    count, host, dmg, rates = args[0], args[1], args[2], args[3:]
    types = []
    for line in open(count):
        if line.strip().startswith("COUNT "):
            types.append(kv(line))
    tot_p = sum(float(t["passes"]) for t in types)
    w = {t["type"]: float(t["passes"]) / tot_p for t in types}
    mix = {"mul": 0.0, "add": 0.0, "div": 0.0, "exp": 0.0, "spring": 0.0, "exp_flop": 0.0}
    print("executed per pass (lane loops + scalar, exp's own operations included):")
    for t in types:
        mul = float(t["mul"]) + float(t["exp_mul"]) + float(t["scalar_mul"])
        add = float(t["add"]) + float(t["exp_add"]) + float(t["scalar_add"])
        div = float(t["div"]) + float(t["scalar_div"])
        spring = float(t["springs_per_step"]) * float(t["exec_steps"]) * 7.0
        expf = float(t["exp_mul"]) + float(t["exp_add"])
        print("  %-13s share %.3f: mul %.4g add %.4g div %.3g exp %.4g -> %.4g flop (springs %.4g, exp %.4g); "
              "model count %.4g" % (t["type"], w[t["type"]], mul, add, div, float(t["exp"]), mul + add + div, spring,
                                    expf, float(t["model"])))
        for k, v in (("mul", mul), ("add", add), ("div", div), ("exp", float(t["exp"])), ("spring", spring),
                     ("exp_flop", expf)):
            mix[k] += w[t["type"]] * v
    flop = mix["mul"] + mix["add"] + mix["div"]
    print("  mix: mul %.4g add %.4g div %.3g exp %.4g -> %.4g flop per pass; springs %.4g (%.0f %%), exp %.4g (%.0f %%)"
          % (mix["mul"], mix["add"], mix["div"], mix["exp"], flop, mix["spring"], 100 * mix["spring"] / flop,
             mix["exp_flop"], 100 * mix["exp_flop"] / flop))

    best = {}
    for f in rates:
        for line in open(f):
            if line.startswith("RATES"):
                for k, v in kv(line).items():
                    a, b = (float(x) for x in v.split(","))
                    o = best.get(k, (0.0, 0.0))
                    best[k] = (max(o[0], a), max(o[1], b))
    R = {k: best["cpu_" + k][1] * 1e9 for k in ("muladd", "add", "mul", "spring", "matvec", "exp", "sqrt", "div")}
    R["dgemm_cpu"] = max(best["cpu_dgemm"][1], best["cpu_dgemm_before"][1]) * 1e9
    print("\nrates, 2 threads, best per CPU second over %d runs (Gflop/s): " % len(rates) +
          ", ".join("%s %.2f" % (k, v * 1e-9) for k, v in R.items()))

    syn = hostcpu = kern = None
    for hf in host.split(","):  # several host runs: the smallest of each time
        for line in open(hf):
            m = re.search(r"road synthesis .*: ([\d.]+) ms CPU per realization", line)
            if m:
                v = float(m.group(1)) * 1e-3
                syn = v if syn is None else min(syn, v)
            m = re.search(r"1 thread\(s\).*of which kernel ([\d.]+) ms and host side .* ([\d.]+) ms \(", line)
            if m:
                k, h = float(m.group(1)) * 1e-3, float(m.group(2)) * 1e-3
                kern = k if kern is None else min(kern, k)
                hostcpu = h if hostcpu is None else min(hostcpu, h)
    dcpu = dfl = None
    for line in open(dmg):
        m = re.search(r"damage stage .*:\s+([\d.]+) ms CPU", line)
        if m:
            dcpu = float(m.group(1)) * 1e-3
        m = re.search(r"([\d.e+]+) counted flops per realization", line)
        if m:
            dfl = float(m.group(1))
    if dmg_flops:
        dfl = dmg_flops
    other_host = hostcpu - syn
    print("host side, 1 thread, CPU per pass: road synthesis %.3f ms, the rest of the host side %.3f ms; kernel %.3f ms "
          "(%.2f Gflop/s per core executed); damage %.3f ms for %.4g flop (%.2f Gflop/s per core)"
          % (syn * 1e3, other_host * 1e3, kern * 1e3, flop / kern * 1e-9, dcpu * 1e3, dfl, dfl / dcpu * 1e-9))

    N = passes
    V1 = N * flop / R["muladd"]
    V2 = N * max(mix["add"] / R["add"], mix["mul"] / R["mul"])
    rest = flop - mix["spring"] - mix["exp_flop"]
    V3 = N * (mix["spring"] / R["spring"] + mix["exp_flop"] / R["exp"] + rest / R["matvec"])
    Vd = N * flop / R["dgemm_cpu"]
    D1 = N * dfl / R["muladd"]
    Dd = N * dfl / R["dgemm_cpu"]
    S = N * syn / 2.0
    H = N * other_host / 2.0
    print("\n%.0f passes on 2 cores:" % N)
    print("  vehicle at the non-FMA mul+add peak (all flops):          %6.1f s" % V1)
    print("  vehicle, FP-port bound (adds on the add pipes alone):       %6.1f s" % V2)
    print("  vehicle at DGEMM's rate:                                   %6.1f s" % Vd)
    print("  vehicle at its own mixes' rates (spring, exp, matvec):     %6.1f s" % V3)
    print("  damage at the mul+add peak / at DGEMM's rate:              %6.1f / %.1f s" % (D1, Dd))
    print("  road synthesis as implemented (measured CPU / 2):          %6.1f s" % S)
    print("  rest of the host side as implemented (measured CPU / 2):   %6.1f s" % H)
    print("  today's pipeline at the measured CPU times (kernel + host + damage) / 2: %.1f s"
          % (N * (kern + hostcpu + dcpu) / 2.0))
    print("  floor, vehicle + damage at peak:            %6.1f s (+ synthesis and host as implemented: %.1f s)"
          % (V1 + D1, V1 + D1 + S + H))
    print("  floor, port bound + damage at peak:         %6.1f s (+ synthesis and host: %.1f s)" % (V2 + D1, V2 + D1 + S + H))
    print("  vehicle at its mixes' rates + damage at DGEMM's: %6.1f s (+ synthesis and host: %.1f s)"
          % (V3 + Dd, V3 + Dd + S + H))
    # what would have to change
    print("\nchanges (vehicle terms scale with the steps; springs term with the springs evaluated):")
    for name, fs, fsp in (("dt 1 ms (half the steps)", 0.5, 0.5), ("25 springs per tire (half the spring work)", 1.0, 0.5),
                          ("dt 1 ms and 25 springs", 0.5, 0.25)):
        f_sp = mix["spring"] * fsp
        f_rest = (flop - mix["spring"]) * fs
        v1 = N * (f_sp + f_rest) / R["muladd"]
        v3 = N * (f_sp / R["spring"] + mix["exp_flop"] * fs / R["exp"] + (rest * fs) / R["matvec"])
        print("  %-44s vehicle %5.1f s at peak, %5.1f s at its mixes' rates; totals with damage at peak, synthesis, "
              "host: %5.1f / %5.1f s" % (name, v1, v3, v1 + D1 + S + H, v3 + D1 + S + H))
    fma_ports = N * max(mix["mul"] / R["mul"], (mix["add"] - mix["mul"]) / R["add"])
    print("  FMA contraction (every mul fused with an add: the FMA pipes take the muls, the add pipes the rest): "
          "port bound %.1f s (was %.1f s); Zen 1's peak is 8 flop/cycle either way" % (fma_ports, V2))


if __name__ == "__main__":
    main()
