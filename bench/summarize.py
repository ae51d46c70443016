#!/usr/bin/python3
"""Markdown table of viomc_bench medians, one column per result file.

usage: bench/summarize.py LABEL=results.json[+more.json] [LABEL=... ...]

Each file is `viomc_bench --benchmark_repetitions=N --benchmark_format=json` output; the table
shows each benchmark's median over the repetitions in CPU time (one thread; on a shared virtual
machine it leaves out the time the CPU was taken away, which inflates real time), and for BM_EkfUpdate/N the ratio
to BM_EkfUpdateFloor/N of the same file.
"""
import json
import sys


# Benchmarks whose name changed, under their current name.
RENAMED = {"BM_EkfTrial/iterations:3": "BM_EkfTrial/60/iterations:3"}


def medians(path):
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = b["run_name"] if "run_name" in b else b["name"]
        name = RENAMED.get(name, name)
        out[name] = (b["cpu_time"], b["time_unit"])
    return out, data.get("context", {})


def fmt(value, unit):
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[unit]
    us = value * scale
    if us >= 1e5:
        return f"{us / 1e6:.2f} s"
    if us >= 100:
        return f"{us / 1e3:.2f} ms"
    return f"{us:.2f} us"


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    columns = []
    for arg in argv[1:]:
        label, _, path = arg.partition("=")
        if not path:
            sys.stderr.write(f"{arg}: expected LABEL=results.json\n")
            return 2
        merged, context = {}, {}
        for part in path.split("+"):
            m, context = medians(part)
            merged.update(m)
        columns.append((label, merged, context))
    names = []
    for _, m, _ in columns:
        names += [n for n in m if n not in names]
    print("| benchmark | " + " | ".join(label for label, _, _ in columns) + " |")
    print("|---|" + "---|" * len(columns))
    for name in names:
        cells = []
        for _, m, _ in columns:
            if name not in m:
                cells.append("")
                continue
            cell = fmt(*m[name])
            if name.startswith("BM_EkfUpdate/"):
                floor = m.get(name.replace("BM_EkfUpdate/", "BM_EkfUpdateFloor/"))
                if floor:
                    cell += f" ({m[name][0] / floor[0]:.2f}x floor)"
            cells.append(cell)
        print(f"| {name} | " + " | ".join(cells) + " |")
    _, _, context = columns[-1]
    print(f"\n{context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz "
          f"({context.get('date', '')})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
