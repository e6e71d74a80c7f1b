"""Checks models/truck.yaml and its tables against the schema of DESIGN §2 and against the
numbers of truck_params.py, until vdyn-gen's loader can do the structural part:

- top-level, body, joint, signal and force keys are the schema's (unknown keys are errors);
- 14 coordinates; every referenced body, coordinate, input, signal and table exists;
- the masses sum to the 3267 kg test mass (Table 1), and the whole vehicle's CoG at the design
  position (forward kinematics through the tables at z̄ = 0, zero steer) is Table 1's
  [-1.162, 0, 0.716];
- the chassis body's mass, COM and inertia equal truck_params.py's;
- each table: header = the variables the YAML implies then its outputs, a regular strictly
  increasing grid in nested order, finite numbers, at most 1000 rows;
- the front tables give az = steer at z̄ = 0 and z = H + z̄ at zero steer, and the right
  table mirrors the left; the steer signals stay inside the front tables' steer range;
- the springs' forces at zero deflection carry the static loads (preloads).

Needs PyYAML (a checking aid only; the generators use the standard library alone).
Run: python3 models/tools/check_truck.py [models/truck.yaml]; exits 1 on the first failures.
"""

import csv
import math
import os
import sys

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import truck_params as P  # noqa: E402
from truck_front_kinematics import cardan, mat_mul, mat_vec, add  # noqa: E402

TOP_KEYS = {"vdyn", "name", "gravity", "integrator", "inputs", "bodies", "joints", "signals",
            "forces", "road"}
BODY_KEYS = {"name", "mass", "com", "inertia"}
JOINT_KEYS = {"name", "type", "parent", "child", "coordinates", "origin", "axis", "table",
              "rheonomic"}
SIGNAL_KEYS = {"name", "from", "gain", "table"}
FORCE_KEYS = {
    "coordinate_spring": {"name", "type", "coordinate", "motion_ratio", "stiffness", "preload",
                          "force"},
    "coordinate_damper": {"name", "type", "coordinate", "motion_ratio", "damping", "force"},
    "point_spring_damper": {"name", "type", "a", "b", "stiffness", "damping", "free_length"},
    "wheel_torque": {"name", "type", "wheel", "input"},
    "aero": {"name", "type", "body", "point", "cd", "area", "air_density"},
    "tyre": {"name", "type", "wheel", "tir", "offset"},
}
MACRO_OUTPUTS = ["x", "y", "z", "ax", "ay", "az"]
MAX_ROWS = 1000

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
    return condition


def close(a, b, tol):
    return abs(a - b) <= tol


class Table:
    """A table CSV read back: its columns, variables (the first n) and rows."""

    def __init__(self, path, variables):
        self.path = path
        with open(path, encoding="utf-8") as f:
            lines = [line for line in f if not line.startswith("#")]
        reader = list(csv.reader(lines))
        self.columns = reader[0]
        self.rows = [[float(v) for v in row] for row in reader[1:]]
        self.n = variables
        self.axes = []
        rel = os.path.relpath(path)
        check(len(self.rows) <= MAX_ROWS, f"{rel}: {len(self.rows)} rows > {MAX_ROWS}")
        check(all(math.isfinite(v) for row in self.rows for v in row), f"{rel}: non-finite")
        # the grid: distinct values of each variable, and nested order (first slowest)
        for k in range(variables):
            values = sorted(set(row[k] for row in self.rows))
            self.axes.append(values)
            steps = [b - a for a, b in zip(values, values[1:])]
            check(steps and min(steps) > 0 and max(steps) - min(steps) < 1e-9 * max(steps) + 1e-12,
                  f"{rel}: variable {self.columns[k]} is not on a regular grid")
        expected = 1
        for axis in self.axes:
            expected *= len(axis)
        check(expected == len(self.rows), f"{rel}: {len(self.rows)} rows for a "
              f"{'x'.join(str(len(a)) for a in self.axes)} grid")
        index = 0
        if variables == 1:
            grid_points = [(a,) for a in self.axes[0]]
        else:
            grid_points = [(a, b) for a in self.axes[0] for b in self.axes[1]]
        for point, row in zip(grid_points, self.rows):
            if not all(close(p, r, 1e-12) for p, r in zip(point, row[:variables])):
                check(False, f"{rel}: row {index + 1} is out of nested grid order")
                break
            index += 1

    def at(self, *point):
        """The row at a grid point (exactly on the grid)."""
        for row in self.rows:
            if all(close(p, r, 1e-12) for p, r in zip(point, row[:self.n])):
                return row
        raise KeyError(f"{self.path}: no grid point {point}")


def main(path):
    base = os.path.dirname(os.path.abspath(path))
    with open(path, encoding="utf-8") as f:
        model = yaml.safe_load(f)
    check(set(model) == TOP_KEYS, f"top-level keys {sorted(set(model) ^ TOP_KEYS)}")
    check(model["vdyn"] == 1 and model["name"] == "truck", "vdyn: 1, name: truck")
    check(model["gravity"] == [0, 0, -9.81], "gravity")
    check(set(model["integrator"]) == {"dt", "max_iterations", "tolerance"}, "integrator keys")
    check(model["road"] == {"type": "flat", "mu": 1.0}, "road")
    inputs = [i["name"] for i in model["inputs"]]
    bodies = {b["name"]: b for b in model["bodies"]}
    for b in model["bodies"]:
        check(set(b) == BODY_KEYS, f"body {b['name']}: keys {sorted(set(b) ^ BODY_KEYS)}")
        check(len(b["com"]) == 3 and len(b["inertia"]) == 6, f"body {b['name']}: com/inertia")
        ixx, iyy, izz = b["inertia"][0:3]
        check(ixx + iyy >= izz and iyy + izz >= ixx and izz + ixx >= iyy and min(ixx, iyy, izz) > 0,
              f"body {b['name']}: inertia violates the triangle inequality")

    # masses and the chassis body against truck_params
    total = sum(b["mass"] for b in model["bodies"])
    check(close(total, P.TEST_MASS, 1e-9), f"masses sum to {total}, not {P.TEST_MASS}")
    chassis = bodies["chassis"]
    check(close(chassis["mass"], P.MASS_CHASSIS, 1e-9), "chassis mass")
    check(close(chassis["com"][0], P.CHASSIS_COM_X, 1e-5)
          and close(chassis["com"][2], P.CHASSIS_COM_Z, 1e-5), "chassis COM vs truck_params")
    for got, want in zip(chassis["inertia"][0:3], P.chassis_inertia()):
        check(close(got, want, 0.1), f"chassis inertia {got} vs {want:.2f}")

    # signals
    signals = {}
    for s in model["signals"]:
        check(set(s) <= SIGNAL_KEYS and ("gain" in s) != ("table" in s), f"signal {s['name']}")
        check(s["from"] in inputs, f"signal {s['name']}: unknown input {s['from']}")
        if "table" in s:
            t = Table(os.path.join(base, s["table"]), 1)
            check(t.columns == [s["from"], s["name"]], f"{s['table']}: header {t.columns}")
            signals[s["name"]] = t

    # joints, coordinates, and the design pose of every body
    coordinates = []
    pose = {"ground": ((0.0, 0.0, 0.0), [[1, 0, 0], [0, 1, 0], [0, 0, 1]])}
    macro_tables = {}
    for j in model["joints"]:
        check(set(j) <= JOINT_KEYS, f"joint {j['name']}: keys {sorted(set(j) - JOINT_KEYS)}")
        check(j["parent"] in pose, f"joint {j['name']}: parent {j['parent']} not yet placed")
        check(j["child"] in bodies, f"joint {j['name']}: unknown child {j['child']}")
        coordinates += j["coordinates"]
        r_p, a_p = pose[j["parent"]]
        if j["type"] == "free":
            check(len(j["coordinates"]) == 6, "free joint: 6 coordinates")
            pose[j["child"]] = ((0.0, 0.0, 0.0), [[1, 0, 0], [0, 1, 0], [0, 0, 1]])
        elif j["type"] == "revolute":
            check(len(j["coordinates"]) == 1 and j["axis"] == [0, 1, 0], f"{j['name']}: spin axis")
            pose[j["child"]] = (add(r_p, mat_vec(a_p, j["origin"])), a_p)
        elif j["type"] == "macro":
            variables = list(j["coordinates"]) + ([j["rheonomic"]] if "rheonomic" in j else [])
            if "rheonomic" in j:
                check(j["rheonomic"] in signals, f"{j['name']}: unknown signal {j['rheonomic']}")
            t = Table(os.path.join(base, j["table"]), len(variables))
            check(t.columns == variables + MACRO_OUTPUTS, f"{j['table']}: header {t.columns}")
            macro_tables[j["name"]] = t
            row = t.at(*([0.0] * len(variables)))[len(variables):]
            pose[j["child"]] = (add(r_p, mat_vec(a_p, row[0:3])),
                                mat_mul(a_p, cardan(row[3], row[4], row[5])))
        else:
            check(False, f"joint {j['name']}: type {j['type']}")
    check(len(coordinates) == 14 and len(set(coordinates)) == 14, f"coordinates {coordinates}")
    check(set(pose) - {"ground"} == set(bodies), "every body placed by a joint")

    # whole-vehicle CoG at the design position
    m_sum = 0.0
    moment = [0.0, 0.0, 0.0]
    for name, b in bodies.items():
        r, a = pose[name]
        g = add(r, mat_vec(a, b["com"]))
        m_sum += b["mass"]
        moment = [mo + b["mass"] * gi for mo, gi in zip(moment, g)]
    cog = [mo / m_sum for mo in moment]
    check(close(cog[0], -P.FRONT_AXLE_TO_COG, 1e-4) and close(cog[1], 0.0, 1e-9)
          and close(cog[2], P.COG_HEIGHT, 1e-4), f"vehicle CoG {cog}")

    # front tables: az = steer at z̄ = 0, z = H + z̄ at steer 0, right mirrors left
    left, right = macro_tables["susp_fl"], macro_tables["susp_fr"]
    worst_az = max(abs(left.at(0.0, d)[7] - d) for d in left.axes[1])
    worst_z = max(abs(left.at(z, 0.0)[4] - (P.FRONT_WHEEL_CENTRE_HEIGHT + z)) for z in left.axes[0])
    check(worst_az < 1e-10, f"front left: az - steer at z̄ = 0 up to {worst_az}")
    check(worst_z < 1e-10, f"front left: z - (H + z̄) at zero steer up to {worst_z}")
    worst_mirror = 0.0
    for z in left.axes[0]:
        for d in left.axes[1]:
            lr, rr = left.at(z, -d), right.at(z, d)
            mirrored = [lr[2], -lr[3], lr[4], -lr[5], lr[6], -lr[7]]
            worst_mirror = max(worst_mirror, max(abs(a - b) for a, b in zip(mirrored, rr[2:])))
    check(worst_mirror < 1e-12, f"front right does not mirror left: {worst_mirror}")
    for name, t in signals.items():
        steers = [row[1] for row in t.rows]
        axis = left.axes[1]
        check(min(steers) > axis[0] and max(steers) < axis[-1],
              f"signal {name} leaves the front tables' steer range")

    # forces: keys, references, preloads
    for f in model["forces"]:
        kind = f.get("type")
        check(kind in FORCE_KEYS and set(f) <= FORCE_KEYS[kind], f"force {f['name']}: keys")
        if "coordinate" in f:
            check(f["coordinate"] in coordinates, f"force {f['name']}: unknown coordinate")
        if kind == "wheel_torque":
            check(f["wheel"] in bodies and f["input"] in inputs, f"force {f['name']}: refs")
        if "force" in f:
            variable = "deflection" if kind == "coordinate_spring" else "velocity"
            t = Table(os.path.join(base, f["force"]["table"]), 1)
            check(t.columns == [variable, "force"], f"{f['force']['table']}: header {t.columns}")
            f["_table"] = t
    forces = {f["name"]: f for f in model["forces"]}
    front = forces["spring_fl"]
    front_wheel_force = front["motion_ratio"] * front["_table"].at(0.0)[1]
    # the knuckle's weight acts on z̄ through its lever (truck_params.KNUCKLE_WEIGHT_LEVER)
    unsprung_front = (bodies["knuckle_fl"]["mass"] * P.KNUCKLE_WEIGHT_LEVER
                      + bodies["wheel_fl"]["mass"])
    check(close(-bodies["knuckle_fl"]["com"][1], P.KNUCKLE_COM_INBOARD, 1e-12), "knuckle COM")
    want_front = P.FRONT_WHEEL_LOAD - unsprung_front * 9.81
    check(close(front_wheel_force, want_front, 1e-6), f"front preload {front_wheel_force}")
    rear_force = forces["spring_ra"]["_table"].at(0.0)[1]
    unsprung_rear = bodies["rear_axle"]["mass"] + 2 * bodies["wheel_rl"]["mass"]
    want_rear = P.REAR_AXLE_LOAD - unsprung_rear * 9.81
    check(close(rear_force, want_rear, 1e-6), f"rear preload {rear_force}")
    for name in ("bump_fl", "bump_ra", "bump_roll_ra"):
        check(abs(forces[name]["_table"].at(0.0)[1]) < 1e-3, f"{name}: force at design")
    for name in ("damper_fl", "damper_ra"):
        t = forces[name]["_table"]
        check(t.at(0.0)[1] == 0.0 and -t.at(-1.0)[1] > t.at(1.0)[1] > 0, f"{name}: asymmetry")

    print(f"masses: {total:.1f} kg (test mass {P.TEST_MASS}); vehicle CoG at design "
          f"[{cog[0]:.5f}, {cog[1]:.5f}, {cog[2]:.5f}]")
    print(f"front wheel force at z̄ = 0: {front_wheel_force:.1f} N; "
          f"rear heave: {rear_force:.1f} N")
    print(f"front: max |az - steer| at z̄ = 0 {worst_az:.1e} rad, mirror error {worst_mirror:.1e}")
    if failures:
        for message in failures:
            print("FAIL:", message)
        return 1
    print("truck.yaml: all checks passed")
    return 0


if __name__ == "__main__":
    models = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    default = os.path.join(models, "truck.yaml")
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else default))
