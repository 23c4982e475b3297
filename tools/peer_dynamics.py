#!/usr/bin/env python3
"""Measuring instrument (not part of the product, imported by nothing).

Compare articheck's analytic dynamics fixtures (pendulum, incline) with MuJoCo,
PyBullet and articheck's own `simulate --release ... --trace`. Every simulator
is sampled as a joint-position trace at the same rate and measured by the same
code: period from interpolated zero crossings of the central-difference joint
velocity; slider acceleration from a least-squares quadratic fit over 1 s.

usage: python peer_dynamics.py FIXTURE_DIR [--articheck BIN] [--rate 240]
  FIXTURE_DIR is what `articheck gen dynamics --out DIR` wrote (DIR or DIR/dynamics).
"""
import argparse, csv, json, math, os, subprocess, sys, tempfile
import numpy as np

G = 9.81


def period_from_trace(t, q):
    v = np.gradient(q, t)
    s = np.sign(v)
    idx = np.where((s[:-1] != 0) & (s[:-1] != s[1:]))[0]
    idx = idx[idx > 1]  # skip the release sample (v = 0 exactly)
    tc = [t[i] + (t[i + 1] - t[i]) * v[i] / (v[i] - v[i + 1]) for i in idx]
    if len(tc) < 3:
        return float("nan"), len(tc)
    half = np.polyfit(np.arange(len(tc)), tc, 1)[0]  # crossings every half period
    return 2.0 * half, len(tc)


def accel_from_trace(t, q, t_end=1.0):
    m = t <= t_end + 1e-9
    return 2.0 * np.polyfit(t[m], q[m], 2)[0]


# ---------------------------------------------------------------- MuJoCo
def mujoco_trace(urdf, joint, q0, duration, rate, substeps):
    import mujoco
    m = mujoco.MjModel.from_xml_path(urdf)
    m.opt.gravity[:] = (0, 0, -G)
    m.opt.timestep = 1.0 / (rate * substeps)
    jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, joint)
    assert m.dof_damping.max(initial=0) == 0 and m.dof_frictionloss.max(initial=0) == 0
    d = mujoco.MjData(m)
    adr = m.jnt_qposadr[jid]
    d.qpos[adr] = q0
    mujoco.mj_forward(m, d)
    n = int(round(duration * rate))
    t, q = [0.0], [d.qpos[adr]]
    for k in range(n):
        for _ in range(substeps):
            mujoco.mj_step(m, d)
        t.append((k + 1) / rate); q.append(d.qpos[adr])
    return m, np.array(t), np.array(q)


def mujoco_axis_inertia(urdf, joint):
    """Inertia about the hinge axis as MuJoCo compiled it (ipos, iquat, diag)."""
    import mujoco
    m = mujoco.MjModel.from_xml_path(urdf)
    d = mujoco.MjData(m); mujoco.mj_forward(m, d)
    jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, joint)
    b = m.jnt_bodyid[jid]
    R = d.ximat[b].reshape(3, 3)
    Ic = R @ np.diag(m.body_inertia[b]) @ R.T
    a = d.xaxis[jid]; r = d.xipos[b] - d.xanchor[jid]
    rp = r - a * (r @ a)
    return float(a @ Ic @ a + m.body_mass[b] * rp @ rp), m.body_ipos[b].copy(), m.body_iquat[b].copy()


# ---------------------------------------------------------------- PyBullet
def pybullet_trace(urdf, joint, q0, duration, rate, substeps, inertia_from_file=True):
    import pybullet as p
    c = p.connect(p.DIRECT)
    try:
        p.setGravity(0, 0, -G, physicsClientId=c)
        p.setTimeStep(1.0 / (rate * substeps), physicsClientId=c)
        flags = p.URDF_USE_INERTIA_FROM_FILE if inertia_from_file else 0
        body = p.loadURDF(urdf, useFixedBase=True, flags=flags, physicsClientId=c)
        j = [i for i in range(p.getNumJoints(body, physicsClientId=c))
             if p.getJointInfo(body, i, physicsClientId=c)[1].decode() == joint][0]
        for link in range(-1, p.getNumJoints(body, physicsClientId=c)):
            # pybullet's defaults: linearDamping 0.04, angularDamping 0.04 on every link
            p.changeDynamics(body, link, linearDamping=0, angularDamping=0, jointDamping=0,
                             physicsClientId=c)
        p.setJointMotorControl2(body, j, p.VELOCITY_CONTROL, force=0, physicsClientId=c)
        p.resetJointState(body, j, q0, 0.0, physicsClientId=c)
        info = p.getDynamicsInfo(body, j, physicsClientId=c)
        n = int(round(duration * rate))
        t, q = [0.0], [p.getJointState(body, j, physicsClientId=c)[0]]
        for k in range(n):
            for _ in range(substeps):
                p.stepSimulation(physicsClientId=c)
            t.append((k + 1) / rate); q.append(p.getJointState(body, j, physicsClientId=c)[0])
        return info, np.array(t), np.array(q)
    finally:
        p.disconnect(c)


# ---------------------------------------------------------------- articheck
def articheck_trace(bin_, urdf, joint, q0, duration, rate):
    with tempfile.TemporaryDirectory() as td:
        out = os.path.join(td, "q.csv")
        cmd = [bin_, "simulate", urdf, "--release", f"{joint}={q0!r}", "--duration", str(duration),
               "--rate", str(rate), "--no-reach", "--trace", out]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if not os.path.exists(out):
            raise RuntimeError(f"articheck failed ({r.returncode}): {r.stderr[-500:]}")
        with open(out) as f:
            rows = list(csv.DictReader(f))
        return " ".join(cmd), np.array([float(x["t"]) for x in rows]), np.array([float(x[joint]) for x in rows])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("fixtures")
    ap.add_argument("--articheck", default=os.path.join(os.path.dirname(__file__), "..", "target", "release", "articheck"))
    ap.add_argument("--rate", type=int, default=240, help="samples per second (and steps, x substeps)")
    ap.add_argument("--substeps", type=int, default=1, help="peer physics steps per sample")
    ap.add_argument("--small", type=float, default=0.05, help="small release amplitude (rad)")
    a = ap.parse_args()
    root = a.fixtures
    if os.path.isdir(os.path.join(root, "dynamics")):
        root = os.path.join(root, "dynamics")
    pend = os.path.join(root, "pendulum", "pendulum.urdf")
    inc = os.path.join(root, "incline", "incline.urdf")
    tp = json.load(open(os.path.join(root, "pendulum", "truth.json")))
    ti = json.load(open(os.path.join(root, "incline", "truth.json")))
    eq, hj, sj = tp["equilibrium"], tp["joint"], ti["joint"]

    import mujoco, pybullet
    from importlib.metadata import version
    print(f"mujoco {mujoco.__version__}, pybullet {version('pybullet')} (API {pybullet.getAPIVersion()}), numpy {np.__version__}; "
          f"rate {a.rate} Hz, peer substeps {a.substeps}, g {G}")
    I_mj, ipos, iquat = mujoco_axis_inertia(pend, hj)
    print(f"inertia about hinge: truth {tp['inertia_about_axis']:.6f}, MuJoCo compiled {I_mj:.6f} "
          f"(body_ipos {np.round(ipos, 4)}, body_iquat {np.round(iquat, 4)})")

    # closed-form small-angle period at the actual amplitude used (finite-amplitude correction)
    def K(k):  # complete elliptic integral of the first kind, AGM
        a0, b0 = 1.0, math.sqrt(1 - k * k)
        for _ in range(40):
            a0, b0 = (a0 + b0) / 2, math.sqrt(a0 * b0)
        return math.pi / (2 * a0)
    w = math.sqrt(tp["inertia_about_axis"] / (tp["mass"] * G * tp["com_distance"]))
    cases = [
        (f"period, amp {a.small} rad", tp["period_small_angle"], 4 * w * K(math.sin(a.small / 2)), eq + a.small, 5.0),
        (f"period, amp {tp['release_amplitude']:.4f} rad", tp["period_at_amplitude"], None, eq + tp["release_amplitude"], 5.0),
    ]
    rows = []
    for name, truth, truth_amp, q0, dur in cases:
        _, t, q = mujoco_trace(pend, hj, q0, dur, a.rate, a.substeps); mj = period_from_trace(t, q)[0]
        info, t, q = pybullet_trace(pend, hj, q0, dur, a.rate, a.substeps); pb = period_from_trace(t, q)[0]
        _, t, q = pybullet_trace(pend, hj, q0, dur, a.rate, a.substeps, inertia_from_file=False); pb0 = period_from_trace(t, q)[0]
        cmd, t, q = articheck_trace(a.articheck, pend, hj, q0, dur, a.rate); ac = period_from_trace(t, q)[0]
        rows.append((name, truth, mj, pb, ac))
        if truth_amp is not None:
            rows.append((name + " (T0·K corr.)", truth_amp, mj, pb, ac))
        print(f"  [{name}] release q0={q0:.6f}; pybullet dyn info (mass, local inertia diag, inertial pos, orn): "
              f"{info[0]}, {np.round(info[2], 6)}, {np.round(info[3], 4)}, {np.round(info[4], 4)}; "
              f"pybullet WITHOUT URDF_USE_INERTIA_FROM_FILE: T={pb0:.6f}")
        print(f"  articheck: {cmd}")
    _, t, q = mujoco_trace(inc, sj, 0.0, 1.0, a.rate, a.substeps); mj = accel_from_trace(t, q)
    _, t, q = pybullet_trace(inc, sj, 0.0, 1.0, a.rate, a.substeps); pb = accel_from_trace(t, q)
    cmd, t, q = articheck_trace(a.articheck, inc, sj, 0.0, 1.0, a.rate); ac = accel_from_trace(t, q)
    print(f"  articheck: {cmd}")
    rows.append(("incline accel (m/s²)", ti["acceleration"], mj, pb, ac))

    rel = lambda x, y: (x - y) / y
    print(f"\n{'quantity':34s} {'closed form':>12s} {'MuJoCo':>12s} {'PyBullet':>12s} {'articheck':>12s} "
          f"{'err MJ':>10s} {'err PB':>10s} {'err AC':>10s}")
    for name, tr, mj, pb, ac in rows:
        print(f"{name:34s} {tr:12.6f} {mj:12.6f} {pb:12.6f} {ac:12.6f} "
              f"{rel(mj, tr):+10.2e} {rel(pb, tr):+10.2e} {rel(ac, tr):+10.2e}")


if __name__ == "__main__":
    main()
