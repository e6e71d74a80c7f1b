"""Front macro-joint tables of the truck (seed §II-D; DESIGN §3): the kinematics of a plausible
short-long-arm double wishbone with a rack-driven tie rod, solved by Newton at every grid point
(z̄, δ), written as models/tables/truck_front_left.csv and truck_front_right.csv.

Coordinates of the table:
- z̄ (zbar_fl / zbar_fr): the lower wishbone's rotation, expressed as the vertical travel of
  the wheel centre it gives at zero steer (positive in jounce, wheel up relative to the
  chassis). At δ = 0 it is exactly the wheel centre's vertical travel; with steer applied the
  lower arm (and so the coil-over on it) stays put while the wheel centre moves with the
  kingpin inclination and caster, so the steering jacking effect is in the table and the
  coordinate springs see the real spring deflection.
- δ (steer_fl / steer_fr): the wheel steer angle the steering signal supplies. At z̄ = 0 the
  rack position is solved so that the knuckle's az equals δ exactly; at other z̄ the same rack
  position is used, so the table carries bump steer.
Outputs: the knuckle frame (origin at the wheel centre, axes along the chassis' at design: no
static camber or toe) as x, y, z and Cardan x-y-z angles ax, ay, az in the chassis frame.

The right table mirrors the left (y -> -y): right(z̄, δ) = S left(z̄, -δ) with
S = diag(1, -1, 1), i.e. (x, -y, z, -ax, ay, -az).

Standard library only; deterministic. Run: python3 truck_front_kinematics.py
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import truck_params as P  # noqa: E402
from table_csv import grid, tables_dir, write_table  # noqa: E402

# --- Geometry, left side, chassis frame at design ride height ------------------------------
# Plausible light-truck SLA values: kingpin inclination 10.0°, caster 3.5°, scrub radius
# ~41 mm, lower arm 0.42 m and upper arm 0.30 m long (front view), upper arm inclined so the
# front view swing arm is ~2.4 m (roll centre ~85 mm above ground), both arm axes inclined in
# side view for a little anti-dive, tie rod behind the axle (rear steer), rack inner joints at
# y = ±0.39 m, 4 mm below the outer joints: the height that gives ~0.1° toe-out per 100 mm
# jounce (mild roll understeer).
H = P.FRONT_WHEEL_CENTRE_HEIGHT
WHEEL_CENTRE = (0.0, P.TRACK_FRONT / 2.0, H)
LOWER_BALL_JOINT = (0.005, 0.800, H - 0.135)
UPPER_BALL_JOINT = (0.005 - 0.32 * math.tan(math.radians(3.5)),
                    0.800 - 0.32 * math.tan(math.radians(10.0)), H - 0.135 + 0.32)
LOWER_PIVOT_FRONT = (0.22, 0.38, H - 0.130)
LOWER_PIVOT_REAR = (-0.20, 0.38, H - 0.120)
UPPER_PIVOT_FRONT = (0.13, 0.44, H + 0.140)
UPPER_PIVOT_REAR = (-0.15, 0.44, H + 0.160)
TIE_ROD_OUTER = (-0.150, 0.770, H - 0.060)
TIE_ROD_INNER = (-0.150, 0.390, H - 0.064)

# --- Grid -----------------------------------------------------------------------------------
ZBAR_RANGE = (-0.12, 0.12, 25)  # m, 10 mm steps
STEER_RANGE = (-0.75, 0.75, 31)  # rad at the wheel, 0.05 rad steps


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def norm(a):
    return math.sqrt(dot(a, a))


def scale(s, a):
    return tuple(s * x for x in a)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def mat_vec(m, v):
    return tuple(dot(row, v) for row in m)


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def cardan(ax, ay, az):
    """R = Rx(ax) Ry(ay) Rz(az), the seed's x-y-z sequence (DESIGN §3)."""
    ca, sa = math.cos(ax), math.sin(ax)
    cb, sb = math.cos(ay), math.sin(ay)
    cc, sc = math.cos(az), math.sin(az)
    rx = [[1, 0, 0], [0, ca, -sa], [0, sa, ca]]
    ry = [[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]]
    rz = [[cc, -sc, 0], [sc, cc, 0], [0, 0, 1]]
    return mat_mul(mat_mul(rx, ry), rz)


def rotate_about_axis(point, origin, axis, angle):
    """Rodrigues' rotation of `point` about the line through `origin` along unit `axis`."""
    v = sub(point, origin)
    c, s = math.cos(angle), math.sin(angle)
    rotated = add(add(scale(c, v), scale(s, cross(axis, v))), scale(dot(axis, v) * (1 - c), axis))
    return add(origin, rotated)


def solve_linear(a, b):
    """Gaussian elimination with partial pivoting; `a` is n×n, `b` length n."""
    n = len(b)
    m = [list(a[i]) + [b[i]] for i in range(n)]
    for col in range(n):
        pivot = max(range(col, n), key=lambda r: abs(m[r][col]))
        if abs(m[pivot][col]) < 1e-14:
            raise ArithmeticError("singular Jacobian in the kinematic solve")
        m[col], m[pivot] = m[pivot], m[col]
        for r in range(col + 1, n):
            f = m[r][col] / m[col][col]
            for c in range(col, n + 1):
                m[r][c] -= f * m[col][c]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (m[r][n] - sum(m[r][c] * x[c] for c in range(r + 1, n))) / m[r][r]
    return x


def newton(residual, x0, tolerance=1e-13, max_iterations=50):
    """Newton on residual(x) = 0 with a central-difference Jacobian (offline tool: accuracy
    of the Jacobian only affects the convergence rate, not the converged answer)."""
    x = list(x0)
    for _ in range(max_iterations):
        f = residual(x)
        h = 1e-7
        columns = []
        for j in range(len(x)):
            xp = list(x)
            xm = list(x)
            xp[j] += h
            xm[j] -= h
            fp, fm = residual(xp), residual(xm)
            columns.append([(fp[i] - fm[i]) / (2 * h) for i in range(len(f))])
        jac = [[columns[j][i] for j in range(len(x))] for i in range(len(f))]
        dx = solve_linear(jac, [-v for v in f])
        x = [xi + di for xi, di in zip(x, dx)]
        if max(abs(d) for d in dx) < tolerance:
            return x
    raise ArithmeticError("kinematic Newton did not converge")


def local(point):
    """A knuckle point in the knuckle frame (origin at the wheel centre, design axes)."""
    return sub(point, WHEEL_CENTRE)


KNUCKLE_LOWER = local(LOWER_BALL_JOINT)
KNUCKLE_UPPER = local(UPPER_BALL_JOINT)
KNUCKLE_TIE_ROD = local(TIE_ROD_OUTER)
UPPER_LENGTH_FRONT = norm(sub(UPPER_BALL_JOINT, UPPER_PIVOT_FRONT))
UPPER_LENGTH_REAR = norm(sub(UPPER_BALL_JOINT, UPPER_PIVOT_REAR))
TIE_ROD_LENGTH = norm(sub(TIE_ROD_OUTER, TIE_ROD_INNER))
LOWER_AXIS = scale(1.0 / norm(sub(LOWER_PIVOT_FRONT, LOWER_PIVOT_REAR)),
                   sub(LOWER_PIVOT_FRONT, LOWER_PIVOT_REAR))  # forward: +θ raises the joint


def knuckle_point(pose, p_local):
    return add(pose[0:3], mat_vec(cardan(pose[3], pose[4], pose[5]), p_local))


def loop_residual(pose, lower_angle, rack):
    """The six closure equations of the knuckle: lower ball joint on the lower arm (3), upper
    ball joint at its two pivot distances (2), tie rod length (1)."""
    lower_arm_joint = rotate_about_axis(LOWER_BALL_JOINT, LOWER_PIVOT_FRONT, LOWER_AXIS,
                                        lower_angle)
    lbj = knuckle_point(pose, KNUCKLE_LOWER)
    ubj = knuckle_point(pose, KNUCKLE_UPPER)
    tro = knuckle_point(pose, KNUCKLE_TIE_ROD)
    tri = add(TIE_ROD_INNER, (0.0, rack, 0.0))
    r = list(sub(lbj, lower_arm_joint))
    r.append(norm(sub(ubj, UPPER_PIVOT_FRONT)) - UPPER_LENGTH_FRONT)
    r.append(norm(sub(ubj, UPPER_PIVOT_REAR)) - UPPER_LENGTH_REAR)
    r.append(norm(sub(tro, tri)) - TIE_ROD_LENGTH)
    return r


DESIGN_POSE = [WHEEL_CENTRE[0], WHEEL_CENTRE[1], WHEEL_CENTRE[2], 0.0, 0.0, 0.0]


def solve_lower_angle(zbar, guess):
    """θ(z̄): the lower-arm angle that puts the wheel centre at H + z̄ with the rack centred.
    Unknowns: pose (6) and θ."""
    def residual(x):
        return loop_residual(x[0:6], x[6], 0.0) + [x[2] - (H + zbar)]
    x = newton(residual, guess)
    return x[6], x[0:6]


def solve_rack(steer, guess):
    """u(δ): the rack travel that steers the knuckle to az = δ at z̄ = 0 (θ = 0)."""
    def residual(x):
        return loop_residual(x[0:6], 0.0, x[6]) + [x[5] - steer]
    x = newton(residual, guess)
    return x[6], x[0:6]


def solve_pose(lower_angle, rack, guess):
    return newton(lambda x: loop_residual(x, lower_angle, rack), guess)


def outward(values):
    """Indices of a symmetric grid ordered from its centre outwards (for continuation)."""
    centre = min(range(len(values)), key=lambda i: abs(values[i]))
    order = [centre]
    for k in range(1, len(values)):
        for i in (centre + k, centre - k):
            if 0 <= i < len(values):
                order.append(i)
    return order


def solve_grid(zbars, steers):
    """poses[i][j] for zbars[i], steers[j]; plus θ(z̄) and u(δ)."""
    lower_angles = [None] * len(zbars)
    start_poses = [None] * len(zbars)
    centre = outward(zbars)[0]
    for i in outward(zbars):
        near = centre if i == centre else (i - 1 if i > centre else i + 1)
        guess = (DESIGN_POSE + [0.0]) if i == centre else (start_poses[near] + [lower_angles[near]])
        lower_angles[i], start_poses[i] = solve_lower_angle(zbars[i], guess)
    racks = [None] * len(steers)
    rack_poses = [None] * len(steers)
    centre_s = outward(steers)[0]
    for j in outward(steers):
        near = centre_s if j == centre_s else (j - 1 if j > centre_s else j + 1)
        guess = (DESIGN_POSE + [0.0]) if j == centre_s else (rack_poses[near] + [racks[near]])
        racks[j], rack_poses[j] = solve_rack(steers[j], guess)
    poses = [[None] * len(steers) for _ in zbars]
    for i in outward(zbars):
        for j in outward(steers):
            if j == centre_s:
                guess = start_poses[i]
            else:
                guess = poses[i][j - 1 if j > centre_s else j + 1]
            poses[i][j] = solve_pose(lower_angles[i], racks[j], guess)
    return poses, lower_angles, racks


def wheel_angles(pose):
    """Camber (deg, negative = top inboard), toe (deg, positive = toe-in), of the left wheel:
    from the spin axis R e_y and the heading R e_x."""
    r = cardan(pose[3], pose[4], pose[5])
    spin = (r[0][1], r[1][1], r[2][1])
    heading = (r[0][0], r[1][0], r[2][0])
    camber = -math.degrees(math.asin(spin[2]))
    toe = -math.degrees(math.atan2(heading[1], heading[0]))
    return camber, toe


def kingpin_angles(pose):
    """Kingpin inclination and caster (deg) of the knuckle in pose."""
    k = sub(knuckle_point(pose, KNUCKLE_UPPER), knuckle_point(pose, KNUCKLE_LOWER))
    return math.degrees(math.atan2(-k[1], k[2])), math.degrees(math.atan2(-k[0], k[2]))


def summary(zbars, steers, poses, racks):
    i0 = min(range(len(zbars)), key=lambda i: abs(zbars[i]))
    j0 = min(range(len(steers)), key=lambda j: abs(steers[j]))
    design = poses[i0][j0]
    lines = ["front double wishbone, left side (right mirrors), steer 0:",
             "  zbar[mm]  camber[deg]  toe-in[deg]  track chg[mm]  x shift[mm]  caster[deg]"
             "  KPI[deg]"]
    for i in range(len(zbars)):
        if abs(round(zbars[i] * 1000)) % 20 != 0 or abs(zbars[i]) > 0.1001:
            continue
        pose = poses[i][j0]
        camber, toe = wheel_angles(pose)
        kpi, caster = kingpin_angles(pose)
        lines.append("  %8.0f  %11.3f  %11.3f  %13.2f  %11.2f  %11.2f  %8.2f" % (
            zbars[i] * 1000, camber, toe, 2000 * (pose[1] - design[1]),
            1000 * (pose[0] - design[0]), caster, kpi))
    # gradients at design by central differences over ±10 mm
    ip, im = i0 + 1, i0 - 1
    dz = zbars[ip] - zbars[im]
    cam_p, toe_p = wheel_angles(poses[ip][j0])
    cam_m, toe_m = wheel_angles(poses[im][j0])
    lines.append("  camber gain  %.3f deg per 100 mm jounce (%.4f rad/m)" % (
        (cam_p - cam_m) / dz * 0.1, math.radians(cam_p - cam_m) / dz))
    lines.append("  bump steer   %.3f deg toe-in per 100 mm jounce (%.4f rad/m)" % (
        (toe_p - toe_m) / dz * 0.1, math.radians(toe_p - toe_m) / dz))
    lines.append("  track change %.2f mm per 100 mm jounce (both sides)" % (
        2000 * (poses[ip][j0][1] - poses[im][j0][1]) / dz * 0.1))
    swing, rc = roll_centre_height()
    lines.append("  front-view swing arm %.2f m, kinematic roll centre %.0f mm above ground" % (
        swing, 1000 * rc))
    lines.append("  kingpin: scrub radius %.1f mm, mechanical trail %.1f mm, ground track %.3f m" %
                 scrub_and_trail())
    lines.append("  steer (z̄ = 0):  delta[deg]  rack[mm]  camber[deg]  wheel centre dz[mm]")
    for j in range(len(steers)):
        if j % 5 != 0:
            continue
        pose = poses[i0][j]
        camber, _ = wheel_angles(pose)
        lines.append("                 %10.2f  %8.2f  %11.3f  %19.2f" % (
            math.degrees(steers[j]), 1000 * racks[j], camber, 1000 * (pose[2] - design[2])))
    return "\n".join(lines)


def roll_centre_height():
    """Front-view (y, z) instant centre of the arms at design, and the kinematic roll centre
    height where the line from the contact point through it crosses y = 0."""
    def front_view_line(outer, pivot_a, pivot_b):
        inner = ((pivot_a[1] + pivot_b[1]) / 2.0, (pivot_a[2] + pivot_b[2]) / 2.0)
        return (outer[1], outer[2]), inner
    (p1, p2) = front_view_line(LOWER_BALL_JOINT, LOWER_PIVOT_FRONT, LOWER_PIVOT_REAR)
    (p3, p4) = front_view_line(UPPER_BALL_JOINT, UPPER_PIVOT_FRONT, UPPER_PIVOT_REAR)
    d1 = (p2[0] - p1[0], p2[1] - p1[1])
    d2 = (p4[0] - p3[0], p4[1] - p3[1])
    det = d1[0] * -d2[1] - d1[1] * -d2[0]
    t = ((p3[0] - p1[0]) * -d2[1] - (p3[1] - p1[1]) * -d2[0]) / det
    ic = (p1[0] + t * d1[0], p1[1] + t * d1[1])
    contact = (WHEEL_CENTRE[1], 0.0)
    height = contact[1] + (ic[1] - contact[1]) * (0.0 - contact[0]) / (ic[0] - contact[0])
    return WHEEL_CENTRE[1] - ic[0], height


def scrub_and_trail():
    k = sub(UPPER_BALL_JOINT, LOWER_BALL_JOINT)
    t = -LOWER_BALL_JOINT[2] / k[2]
    ground = add(LOWER_BALL_JOINT, scale(t, k))
    return (1000 * (WHEEL_CENTRE[1] - ground[1]), 1000 * (ground[0] - WHEEL_CENTRE[0]),
            2 * ground[1])


def main():
    zbars = grid(*ZBAR_RANGE)
    steers = grid(*STEER_RANGE)
    poses, _, racks = solve_grid(zbars, steers)
    provenance = [
        "generated by models/tools/truck_front_kinematics.py (do not edit): double-wishbone "
        "kinematics solved by Newton per grid point; see models/README.md",
        "zbar = lower-arm travel as wheel-centre vertical travel at zero steer [m]; steer = "
        "wheel steer angle (az at zbar = 0) [rad]; x y z [m] ax ay az [rad] = knuckle frame "
        "in the chassis frame (Cardan x-y-z)",
    ]
    out = tables_dir()
    for side, mirror in (("fl", False), ("fr", True)):
        rows = []
        for i, z in enumerate(zbars):
            for j, d in enumerate(steers):
                if mirror:
                    # right(z̄, δ) = S left(z̄, -δ); the steer grid is symmetric.
                    p = poses[i][len(steers) - 1 - j]
                    rows.append((z, d, p[0], -p[1], p[2], -p[3], p[4], -p[5]))
                else:
                    p = poses[i][j]
                    rows.append((z, d) + tuple(p))
        name = "truck_front_left.csv" if side == "fl" else "truck_front_right.csv"
        write_table(os.path.join(out, name), provenance,
                    ["zbar_" + side, "steer_" + side, "x", "y", "z", "ax", "ay", "az"], rows)
    print(summary(zbars, steers, poses, racks))
    i0 = zbars.index(min(zbars, key=abs))
    worst = max(abs(poses[i0][j][5] - steers[j]) for j in range(len(steers)))
    print("  max |az - steer| at z̄ = 0: %.2e rad" % worst)
    i0 = zbars.index(min(zbars, key=abs))
    j0 = steers.index(min(steers, key=abs))
    h = 1e-5
    up = solve_lower_angle(h, poses[i0][j0] + [0.0])[1]
    down = solve_lower_angle(-h, poses[i0][j0] + [0.0])[1]
    camber_rate = (up[3] - down[3]) / (2 * h)
    print("  d ax / d zbar at design %.5f rad/m (truck_params.FRONT_CAMBER_RATE %.5f)" % (
        camber_rate, P.FRONT_CAMBER_RATE))
    if abs(camber_rate - P.FRONT_CAMBER_RATE) > 1e-5:
        raise SystemExit("truck_params.FRONT_CAMBER_RATE is stale: set it to %.5f" % camber_rate)


if __name__ == "__main__":
    main()
