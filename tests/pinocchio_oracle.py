#!/usr/bin/env python3
"""Independent oracle: builds a vdyn YAML model's kinematic tree in Pinocchio and compares
`vdyn eval`'s M with Pinocchio's CRBA and Q with -nonLinearEffects at random states.

Usage: pinocchio_oracle.py VDYN_BINARY MODEL.yaml [MODEL.yaml ...] [--states N] [--tol T]

Models with revolute, prismatic and free joints are checked; force elements are removed first
(Pinocchio's nonLinearEffects holds gravity and the velocity terms only). A `free` joint is the
chain PX, PY, PZ, RX, RY, RZ, which is exactly vdyn's x, y, z and Cardan x-y-z coordinates.
Prints one line per model with the worst relative errors; exits 1 if any exceeds the tolerance.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import pinocchio as pin
import yaml


def build(model_yaml):
    model = pin.Model()
    model.gravity = pin.Motion(np.array(model_yaml.get("gravity", [0.0, 0.0, -9.81]), float), np.zeros(3))
    bodies = {b["name"]: b for b in model_yaml["bodies"]}
    joints = model_yaml["joints"]
    joint_id_of_body = {"ground": 0}
    # Coordinates in vdyn order: joints-list order. Pinocchio orders them by insertion, so
    # insert in topological order and keep the map.
    vdyn_index = {}
    k = 0
    for j in joints:
        for c in j["coordinates"]:
            vdyn_index[c] = k
            k += 1
    pin_coords = []
    remaining = list(joints)
    while remaining:
        progressed = False
        for j in list(remaining):
            if j["parent"] not in joint_id_of_body:
                continue
            parent = joint_id_of_body[j["parent"]]
            kind = j["type"]
            if kind == "free":
                names = j["coordinates"]
                chain = [pin.JointModelPX(), pin.JointModelPY(), pin.JointModelPZ(),
                         pin.JointModelRX(), pin.JointModelRY(), pin.JointModelRZ()]
                jid = parent
                for jm, name in zip(chain, names):
                    jid = model.addJoint(jid, jm, pin.SE3.Identity(), j["name"] + "_" + name)
                    pin_coords.append(name)
            elif kind in ("revolute", "prismatic"):
                axis = np.array(j["axis"], float)
                axis = axis / np.linalg.norm(axis)
                origin = np.array(j.get("origin", [0.0, 0.0, 0.0]), float)
                jm = (pin.JointModelRevoluteUnaligned(axis) if kind == "revolute"
                      else pin.JointModelPrismaticUnaligned(axis))
                jid = model.addJoint(parent, jm, pin.SE3(np.eye(3), origin), j["name"])
                pin_coords.append(j["coordinates"][0])
            else:
                raise SystemExit(f"{j['name']}: joint type {kind} has no Pinocchio twin")
            b = bodies[j["child"]]
            ixx, iyy, izz, ixy, ixz, iyz = b["inertia"]
            inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], float)
            model.appendBodyToJoint(jid, pin.Inertia(b["mass"], np.array(b["com"], float), inertia),
                                    pin.SE3.Identity())
            joint_id_of_body[j["child"]] = jid
            remaining.remove(j)
            progressed = True
        if not progressed:
            raise SystemExit("joints do not form a tree rooted at ground")
    perm = np.array([vdyn_index[c] for c in pin_coords])  # pin index -> vdyn index
    return model, perm


def vdyn_eval(vdyn, model_path, t, q, qd):
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump({"t": t, "q": list(q), "qd": list(qd), "inputs": {}}, f)
        state = f.name
    try:
        out = subprocess.run([vdyn, "eval", model_path, "--state", state],
                             check=True, capture_output=True, text=True)
    finally:
        os.unlink(state)
    return json.loads(out.stdout)


def check(vdyn, path, states, tol, rng):
    with open(path) as f:
        model_yaml = yaml.safe_load(f)
    kinds = {j["type"] for j in model_yaml["joints"]}
    if not kinds <= {"free", "revolute", "prismatic"}:
        return None
    model, perm = build(model_yaml)
    data = model.createData()
    stripped = dict(model_yaml)
    stripped["forces"] = []
    with tempfile.TemporaryDirectory() as tmp:
        stripped_path = os.path.join(tmp, os.path.basename(path))
        with open(stripped_path, "w") as f:
            yaml.safe_dump(stripped, f)
        worst_m = worst_q = 0.0
        for _ in range(states):
            q_v = rng.uniform(-1.0, 1.0, model.nq)
            qd_v = rng.uniform(-2.0, 2.0, model.nv)
            out = vdyn_eval(vdyn, stripped_path, 0.0, q_v, qd_v)
            m_vdyn = np.array(out["M"])
            q_vdyn = np.array(out["Q"])
            q_pin, v_pin = q_v[perm], qd_v[perm]
            m_pin = pin.crba(model, data, q_pin)
            m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
            nle = pin.nonLinearEffects(model, data, q_pin, v_pin)
            # back to vdyn order
            m_ref = np.empty_like(m_pin)
            m_ref[np.ix_(perm, perm)] = m_pin
            q_ref = np.empty_like(nle)
            q_ref[perm] = -nle
            worst_m = max(worst_m, np.max(np.abs(m_vdyn - m_ref)) / np.max(np.abs(m_ref)))
            worst_q = max(worst_q, np.max(np.abs(q_vdyn - q_ref)) / max(np.max(np.abs(q_ref)), 1e-300))
    return worst_m, worst_q


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("vdyn")
    ap.add_argument("models", nargs="+")
    ap.add_argument("--states", type=int, default=20)
    ap.add_argument("--tol", type=float, default=1e-9)
    args = ap.parse_args()
    rng = np.random.default_rng(20201)
    failed = checked = 0
    for path in args.models:
        result = check(args.vdyn, path, args.states, args.tol, rng)
        if result is None:
            print(f"{path}: skipped (joint types without a Pinocchio twin)")
            continue
        checked += 1
        worst_m, worst_q = result
        ok = worst_m <= args.tol and worst_q <= args.tol
        failed += not ok
        print(f"{path}: max relative error M {worst_m:.3e}, Q {worst_q:.3e} over {args.states} states "
              f"{'ok' if ok else 'FAILED'} (tol {args.tol:.0e})")
    if checked == 0:
        print("no model was checked")
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
