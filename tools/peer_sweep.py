#!/usr/bin/env python3
"""Measuring instrument (not part of the product, imported by nothing).

Whole process against whole process: `articheck check URDF` (default sweep, or
with the extra flags given) against the python-fcl peer `sweep_fcl.py URDF
--steps 64 --repeat 1`, one asset at a time, each command timed from launch to
exit (interpreter start, imports, loading and all), runs interleaved so that
both see the same machine load; medians of --runs per asset. Prints a Markdown
table and the aggregate ratio (sum of medians over sum of medians).

The peer's own time drifts with the machine's load by as much as a change to
articheck gains, so ratios from different runs do not compare two articheck
builds: `--baseline OTHER_BINARY` runs a second build in the same loop (each
asset: ours, the baseline's, the peer's, per run) and adds its column.

usage: python peer_sweep.py ASSETS_DIR --peers ../shared/peers --python VENV/bin/python
                            [--articheck target/release/articheck] [--baseline OLD_BINARY]
                            [--runs 3] [-- EXTRA ARTICHECK FLAGS]
The peer's venv is made as ../shared/peers/README.md says.
"""
import argparse, os, statistics, subprocess, sys, tempfile, time


def timed(cmd):
    t = time.perf_counter()
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    return time.perf_counter() - t, r.returncode, r.stderr[-300:]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("assets")
    ap.add_argument("--peers", required=True)
    ap.add_argument("--python", required=True)
    ap.add_argument("--articheck", default="target/release/articheck")
    ap.add_argument("--baseline", help="a second articheck binary, timed in the same loop")
    ap.add_argument("--runs", type=int, default=3)
    # Everything after `--` goes to articheck (argparse alone rejects `-- --flag`).
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    a = ap.parse_args(argv[: len(argv) - len(extra) - (1 if extra else 0)])
    a.extra = extra
    urdfs = sorted(
        os.path.join(d, f) for d, _, fs in os.walk(a.assets, followlinks=True) for f in fs if f.endswith(".urdf")
    )
    peer = os.path.join(a.peers, "sweep_fcl.py")
    out = tempfile.mkdtemp()
    rows, total = [], [0.0, 0.0, 0.0]

    def articheck(binary, u):
        t, rc, err = timed([binary, "check", u, "--format", "json", "-o",
                            os.path.join(out, "a.json"), *a.extra])
        if rc not in (0, 1):
            print(f"{binary} failed on {u}: {err}", file=sys.stderr)
        return t

    for u in urdfs:
        ours, base, theirs = [], [], []
        for _ in range(a.runs):
            ours.append(articheck(a.articheck, u))
            if a.baseline:
                base.append(articheck(a.baseline, u))
            t, rc, err = timed([a.python, peer, u, "--steps", "64", "--repeat", "1",
                                "--json", os.path.join(out, "p.json")])
            theirs.append(t if rc == 0 else float("nan"))
            if rc != 0:
                print(f"peer failed on {u}: {err}", file=sys.stderr)
        mo, mt = statistics.median(ours), statistics.median(theirs)
        mb = statistics.median(base) if base else float("nan")
        name = os.path.relpath(u, a.assets)
        rows.append((name, mt, mo, mb))
        if mt == mt:  # the peer ran
            total[0] += mt
            total[1] += mo
            total[2] += mb if base else 0.0

    def cells(mt, mo, mb, bold=""):
        row = [f"{bold}{mt:.2f}{bold}", f"{bold}{mo:.2f}{bold}", f"{bold}{mt / mo:.1f}×{bold}"]
        if a.baseline:
            row += [f"{bold}{mb:.2f}{bold}", f"{bold}{mt / mb:.1f}×{bold}"]
        return " | ".join(row)

    head = "| asset | python-fcl, 64 steps (s) | articheck (s) | ratio |"
    if a.baseline:
        head += " baseline (s) | baseline ratio |"
    print(head)
    print("|---" * (head.count("|") - 1) + "|")
    for name, mt, mo, mb in rows:
        print(f"| {name} | {cells(mt, mo, mb)} |")
    print(f"| **all the peer ran** | {cells(total[0], total[1], total[2], '**')} |")


if __name__ == "__main__":
    main()
