#!/usr/bin/env python3
"""Measuring instrument (not part of the product, imported by nothing).

Whole process against whole process: `articheck check URDF` (default sweep, or
with the extra flags given) against the python-fcl peer `sweep_fcl.py URDF
--steps 64 --repeat 1`, one asset at a time, each command timed from launch to
exit (interpreter start, imports, loading and all), runs interleaved so that
both see the same machine load; medians of --runs per asset. Prints a Markdown
table and the aggregate ratio (sum of medians over sum of medians).

usage: python peer_sweep.py ASSETS_DIR --peers ../shared/peers --python VENV/bin/python
                            [--articheck target/release/articheck] [--runs 3] [-- EXTRA ARTICHECK FLAGS]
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
    rows, total = [], [0.0, 0.0]
    for u in urdfs:
        ours, theirs = [], []
        for _ in range(a.runs):
            t, rc, err = timed([a.articheck, "check", u, "--format", "json", "-o",
                                os.path.join(out, "a.json"), *a.extra])
            if rc not in (0, 1):
                print(f"articheck failed on {u}: {err}", file=sys.stderr)
            ours.append(t)
            t, rc, err = timed([a.python, peer, u, "--steps", "64", "--repeat", "1",
                                "--json", os.path.join(out, "p.json")])
            theirs.append(t if rc == 0 else float("nan"))
            if rc != 0:
                print(f"peer failed on {u}: {err}", file=sys.stderr)
        mo, mt = statistics.median(ours), statistics.median(theirs)
        name = os.path.relpath(u, a.assets)
        rows.append((name, mt, mo))
        if mt == mt:  # the peer ran
            total[0] += mt
            total[1] += mo
    print("| asset | python-fcl, 64 steps (s) | articheck (s) | ratio |")
    print("|---|---|---|---|")
    for name, mt, mo in rows:
        print(f"| {name} | {mt:.2f} | {mo:.2f} | {mt / mo:.1f}× |")
    print(f"| **all the peer ran** | **{total[0]:.1f}** | **{total[1]:.1f}** | **{total[0] / total[1]:.1f}×** |")


if __name__ == "__main__":
    main()
