#!/usr/bin/env python3
"""Helpers of bench/liggghts/run.sh (standard library only).

  summarise.py parse LOG STEPS [TIMEFILE]   -> one TSV fragment: atoms c0 c1 loop pair builds rss_kb mem_mb status
  summarise.py table RECORDS.tsv            -> the Markdown tables of every part (medians over repetitions)

LOG is LIGGGHTS' screen output of bench/liggghts/in.bench: the timed run is the "Loop time ... for STEPS
steps" block; its "Pair  time" line, "Neighbor list builds" and the preceding "Memory usage per processor"
are taken from it. "BENCH contacts C0 C1" gives the contacts before and after the timed run. TIMEFILE is
the output of /usr/bin/time -v (peak RSS), if any.
"""
import re
import statistics
import sys
from collections import OrderedDict, defaultdict

FIELDS = ["part", "n", "config", "ref", "rep", "ranks", "atoms", "steps", "c0", "c1", "loop", "pair",
          "builds", "rss_kb", "mem_mb", "status", "log"]


def parse(log, steps, timefile=None):
    atoms = c0 = c1 = loop = pair = builds = mem = "nan"
    rss = "nan"
    status = "fail"
    try:
        lines = open(log, errors="replace").read().splitlines()
    except OSError:
        lines = []
    last_mem = "nan"
    in_block = False
    for line in lines:
        m = re.match(r"Memory usage per processor = ([0-9.eE+-]+) Mbytes", line)
        if m:
            last_mem = m.group(1)
        m = re.match(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", line)
        if m:
            in_block = int(m.group(3)) == int(steps)
            if in_block:
                loop, atoms, mem = m.group(1), m.group(4), last_mem
            continue
        if in_block:
            m = re.match(r"Pair  time \(%\) = ([0-9.eE+-]+)", line)
            if m:
                pair = m.group(1)
            m = re.match(r"Neighbor list builds = (\d+)", line)
            if m:
                builds = m.group(1)
                in_block = False
        m = re.match(r"BENCH contacts ([0-9.eE+-]+) ([0-9.eE+-]+)", line)
        if m:
            c0, c1 = m.group(1), m.group(2)
            status = "ok" if loop != "nan" else "fail"
    if any("ERROR" in line for line in lines):
        status = "fail"
    if timefile:
        try:
            for line in open(timefile, errors="replace"):
                m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", line)
                if m:
                    rss = m.group(1)
        except OSError:
            pass
    print("\t".join([atoms, c0, c1, loop, pair, builds, rss, mem, status]))


def num(x):
    try:
        return float(x)
    except ValueError:
        return float("nan")


def med(values):
    values = [v for v in values if v == v]
    return statistics.median(values) if values else float("nan")


def fmt(x, digits=3):
    if x != x:
        return "n/a"
    if x == 0:
        return "0"
    return f"{x:.{digits}g}"


def load(path):
    records = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        parts = line.rstrip("\n").split("\t")
        records.append(dict(zip(FIELDS, parts)))
    return records


def table(path):
    records = load(path)
    groups = OrderedDict()
    for r in records:
        groups.setdefault((r["part"], r["n"]), OrderedDict()).setdefault(r["config"], []).append(r)
    titles = {
        "1": "Cost per contact-step, sintering against hertz/history",
        "2": "1 against 2 MPI ranks",
        "4": "Cost of the optional ingredients",
    }
    memory = defaultdict(dict)
    for (part, n), configs in groups.items():
        if part == "3":
            for config, rs in configs.items():
                memory[config][int(n)] = rs
            continue
        # The heading's sphere count from a run that worked (a failed run has none).
        runs = [r for rs in configs.values() for r in rs]
        first = next((r for r in runs if r["status"] == "ok"), runs[0])
        print(f"### Part {part}: {titles.get(part, '')} ({first['atoms']} spheres, n = {n}, "
              f"{first['steps']} steps)\n")
        by_rep = {(c, r["rep"]): r for c, rs in configs.items() for r in rs}
        speedup = part == "2"
        head = ["configuration", "ranks", "contacts", "ok runs", "loop [s]", "pair [s]",
                "loop [ns/contact-step]", "pair [ns/contact-step]", "reference", "loop / ref", "pair / ref"]
        if speedup:
            head.append("speed-up (loop)")
        head.append("neigh builds")
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for config, rs in configs.items():
            ok = [r for r in rs if r["status"] == "ok"]
            contacts = med([0.5 * (num(r["c0"]) + num(r["c1"])) for r in ok])
            steps = med([num(r["steps"]) for r in ok])
            loop = med([num(r["loop"]) for r in ok])
            pair = med([num(r["pair"]) for r in ok])
            per = contacts * steps
            ref = rs[0]["ref"]
            ratio_loop = ratio_pair = float("nan")
            if ref != "-":
                lr, pr = [], []
                for r in ok:
                    q = by_rep.get((ref, r["rep"]))
                    if q and q["status"] == "ok":
                        lr.append(num(r["loop"]) / num(q["loop"]))
                        pr.append(num(r["pair"]) / num(q["pair"]))
                ratio_loop, ratio_pair = med(lr), med(pr)
            lost = [r for r in ok if r["c0"] != r["c1"]]
            note = " (contacts changed!)" if lost else ""
            row = [config + note, rs[0]["ranks"], fmt(contacts, 6), f"{len(ok)}/{len(rs)}", fmt(loop), fmt(pair),
                   fmt(loop / per * 1e9), fmt(pair / per * 1e9), ref if ref != "-" else "",
                   fmt(ratio_loop), fmt(ratio_pair)]
            if speedup:
                row.append(fmt(1.0 / ratio_loop) if ratio_loop == ratio_loop else "")
            row.append(",".join(sorted({r["builds"] for r in ok})) or "n/a")
            print("| " + " | ".join(row) + " |")
        print()
    if memory:
        print("### Part 3: memory per particle (peak RSS from /usr/bin/time -v, 1 rank)\n")
        head = ["model", "spheres (small, large)", "peak RSS [MB] (small, large)",
                "LIGGGHTS 'Memory usage' [MB] (small, large)", "RSS bytes/particle", "LIGGGHTS bytes/particle"]
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for config, sizes in memory.items():
            if len(sizes) != 2:
                continue
            (ns, rs_small), (nl, rs_large) = sorted(sizes.items())
            def stat(rs, key):
                return med([num(r[key]) for r in rs if r["status"] == "ok"])
            a_s, a_l = stat(rs_small, "atoms"), stat(rs_large, "atoms")
            k_s, k_l = stat(rs_small, "rss_kb"), stat(rs_large, "rss_kb")
            m_s, m_l = stat(rs_small, "mem_mb"), stat(rs_large, "mem_mb")
            row = [config, f"{fmt(a_s, 6)}, {fmt(a_l, 6)}", f"{fmt(k_s / 1024, 4)}, {fmt(k_l / 1024, 4)}",
                   f"{fmt(m_s, 4)}, {fmt(m_l, 4)}", fmt((k_l - k_s) * 1024 / (a_l - a_s), 4),
                   fmt((m_l - m_s) * 1048576 / (a_l - a_s), 4)]
            print("| " + " | ".join(row) + " |")
        print()


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "parse":
        parse(sys.argv[2], sys.argv[3], sys.argv[4] if len(sys.argv) > 4 else None)
    elif len(sys.argv) == 3 and sys.argv[1] == "table":
        table(sys.argv[2])
    else:
        sys.exit(__doc__)
