"""Regenerates every models/tables/car_*.csv (deterministic, standard library only) and prints
the numbers models/car.yaml and models/README.md ("The passenger car") quote: spring rates and
preloads, motion ratios, roll centres, bar rates, the kinematic summaries.

- car_front_left.csv / car_front_right.csv (zbar, steer -> knuckle frame): a McPherson strut
  solved by Newton per grid point: lower ball joint on the lower arm (rotation about its
  pivot axis), the strut's axis (fixed in the knuckle) through the top mount, the tie rod's
  length to the rack.
- car_rear_left.csv / car_rear_right.csv (zbar -> carrier frame): a multi-link rear as its
  kinematic equivalent, two wishbones (lower and upper) and a toe link fixed to the body.
- car_steer_left.csv / car_steer_right.csv: 15:1 overall, 50 % Ackermann.
- car_front_bumpstop.csv, car_rear_bumpstop.csv (wheel-travel stops), car_front_damper.csv,
  car_rear_damper.csv (at the damper).
z̄ is, as for the truck, the lower arm's rotation expressed as the wheel centre's vertical
travel at zero steer (positive in jounce). Table conventions as the truck's
(truck_front_kinematics.py); the right tables mirror the left.

Run from anywhere: python3 models/tools/make_car_tables.py
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import car_params as P  # noqa: E402
from table_csv import grid, tables_dir, write_table  # noqa: E402
# The truck's linkage helpers: Cardan angles, Rodrigues, Newton with a numeric Jacobian.
from truck_front_kinematics import (add, cardan, cross, dot, mat_vec, newton, norm,  # noqa: E402
                                    outward, rotate_about_axis, scale, sub)
from truck_force_laws import softplus  # noqa: E402

BUMP_SOFTNESS = 0.004  # m, the softplus onset of the stops (the truck's)

# --- Front McPherson, left side, chassis frame at design ------------------------------------
HF = P.FRONT_WHEEL_CENTRE_HEIGHT
F_WHEEL_CENTRE = (0.0, P.TRACK_FRONT / 2.0, HF)
F_LOWER_BALL_JOINT = (0.0, 0.700, HF - 0.125)
F_LOWER_PIVOT_FRONT = (0.06, 0.36, HF - 0.105)
F_LOWER_PIVOT_REAR = (-0.30, 0.38, HF - 0.095)
# Top mount: kingpin axis (lower ball joint -> top mount) inclined 12.5 deg, caster 4.0 deg.
F_STRUT_HEIGHT = 0.56  # m from the lower ball joint to the top mount, vertically
F_TOP_MOUNT = (F_LOWER_BALL_JOINT[0] - F_STRUT_HEIGHT * math.tan(math.radians(4.0)),
               F_LOWER_BALL_JOINT[1] - F_STRUT_HEIGHT * math.tan(math.radians(12.5)),
               F_LOWER_BALL_JOINT[2] + F_STRUT_HEIGHT)
# A point of the strut's axis on the knuckle (the strut tube's clamp): the axis leans 2 deg
# less than the kingpin axis in front view (the usual offset of the damper from the steering
# axis), through the top mount.
F_STRUT_LOWER = (F_TOP_MOUNT[0] + 0.36 * math.tan(math.radians(4.0)),
                 F_TOP_MOUNT[1] + 0.36 * math.tan(math.radians(10.5)), F_TOP_MOUNT[2] - 0.36)
F_TIE_ROD_OUTER = (-0.135, 0.680, HF - 0.035)
F_TIE_ROD_INNER = (-0.150, 0.300, HF - 0.029)
# The front bar's drop link on the strut (its travel is ~0.95 of the wheel travel).
F_ZBAR_RANGE = (-0.12, 0.12, 25)
F_STEER_RANGE = (-0.75, 0.75, 31)

# --- Rear multi-link (two-wishbone equivalent), left side ------------------------------------
HR = P.REAR_WHEEL_CENTRE_HEIGHT
XR = -P.WHEELBASE
R_WHEEL_CENTRE = (XR, P.TRACK_REAR / 2.0, HR)
R_LOWER_BALL_JOINT = (XR, 0.700, HR - 0.125)
R_UPPER_BALL_JOINT = (XR - 0.01, 0.640, HR + 0.165)
R_LOWER_PIVOT_FRONT = (XR + 0.20, 0.33, HR - 0.100)
R_LOWER_PIVOT_REAR = (XR - 0.20, 0.33, HR - 0.100)
R_UPPER_PIVOT_FRONT = (XR + 0.14, 0.40, HR + 0.175)
R_UPPER_PIVOT_REAR = (XR - 0.14, 0.40, HR + 0.175)
R_TOE_LINK_OUTER = (XR - 0.13, 0.690, HR - 0.090)
R_TOE_LINK_INNER = (XR - 0.13, 0.320, HR - 0.0637)
# Spring and damper seat on the lower arm: 0.13 m inboard of the ball joint.
R_SPRING_SEAT = (XR, 0.570, HR - 0.108)
R_ZBAR_RANGE = (-0.12, 0.12, 25)


def unit(v):
    return scale(1.0 / norm(v), v)


def knuckle_point(pose, centre, point):
    """`point` (given in the chassis frame at design) carried by the knuckle at `pose`."""
    return add(pose[0:3], mat_vec(cardan(pose[3], pose[4], pose[5]), sub(point, centre)))


def perpendiculars(d):
    """Two unit vectors perpendicular to unit `d` (and to each other)."""
    a = (1.0, 0.0, 0.0) if abs(d[0]) < 0.9 else (0.0, 1.0, 0.0)
    e1 = unit(cross(d, a))
    return e1, cross(d, e1)


F_LOWER_AXIS = unit(sub(F_LOWER_PIVOT_FRONT, F_LOWER_PIVOT_REAR))
F_STRUT_AXIS = unit(sub(F_TOP_MOUNT, F_STRUT_LOWER))  # in the knuckle, at design
F_STRUT_E1, F_STRUT_E2 = perpendiculars(F_STRUT_AXIS)
F_TIE_ROD_LENGTH = norm(sub(F_TIE_ROD_OUTER, F_TIE_ROD_INNER))


def mcpherson_residual(pose, lower_angle, rack):
    """Lower ball joint on the arm (3), top mount on the strut axis (2), tie rod (1)."""
    arm_joint = rotate_about_axis(F_LOWER_BALL_JOINT, F_LOWER_PIVOT_FRONT, F_LOWER_AXIS,
                                  lower_angle)
    r = list(sub(knuckle_point(pose, F_WHEEL_CENTRE, F_LOWER_BALL_JOINT), arm_joint))
    rot = cardan(pose[3], pose[4], pose[5])
    strut_point = knuckle_point(pose, F_WHEEL_CENTRE, F_STRUT_LOWER)
    to_mount = sub(F_TOP_MOUNT, strut_point)
    r.append(dot(to_mount, mat_vec(rot, F_STRUT_E1)))
    r.append(dot(to_mount, mat_vec(rot, F_STRUT_E2)))
    tro = knuckle_point(pose, F_WHEEL_CENTRE, F_TIE_ROD_OUTER)
    r.append(norm(sub(tro, add(F_TIE_ROD_INNER, (0.0, rack, 0.0)))) - F_TIE_ROD_LENGTH)
    return r


def strut_length(pose):
    return norm(sub(F_TOP_MOUNT, knuckle_point(pose, F_WHEEL_CENTRE, F_STRUT_LOWER)))


R_LOWER_AXIS = unit(sub(R_LOWER_PIVOT_FRONT, R_LOWER_PIVOT_REAR))
R_UPPER_FRONT = norm(sub(R_UPPER_BALL_JOINT, R_UPPER_PIVOT_FRONT))
R_UPPER_REAR = norm(sub(R_UPPER_BALL_JOINT, R_UPPER_PIVOT_REAR))
R_TOE_LENGTH = norm(sub(R_TOE_LINK_OUTER, R_TOE_LINK_INNER))


def multilink_residual(pose, lower_angle, _rack):
    """Lower ball joint on the lower arm (3), upper ball joint at its two pivot distances (2),
    toe link length (1)."""
    arm_joint = rotate_about_axis(R_LOWER_BALL_JOINT, R_LOWER_PIVOT_FRONT, R_LOWER_AXIS,
                                  lower_angle)
    r = list(sub(knuckle_point(pose, R_WHEEL_CENTRE, R_LOWER_BALL_JOINT), arm_joint))
    ubj = knuckle_point(pose, R_WHEEL_CENTRE, R_UPPER_BALL_JOINT)
    r.append(norm(sub(ubj, R_UPPER_PIVOT_FRONT)) - R_UPPER_FRONT)
    r.append(norm(sub(ubj, R_UPPER_PIVOT_REAR)) - R_UPPER_REAR)
    tlo = knuckle_point(pose, R_WHEEL_CENTRE, R_TOE_LINK_OUTER)
    r.append(norm(sub(tlo, R_TOE_LINK_INNER)) - R_TOE_LENGTH)
    return r


def rear_seat_height(lower_angle):
    return rotate_about_axis(R_SPRING_SEAT, R_LOWER_PIVOT_FRONT, R_LOWER_AXIS, lower_angle)[2]


class Corner:
    def __init__(self, residual, centre, steered):
        self.residual = residual
        self.steered = steered
        self.centre = centre
        self.design = [centre[0], centre[1], centre[2], 0.0, 0.0, 0.0]

    def lower_angle(self, zbar, guess):
        """θ(z̄) and the pose: the wheel centre at design height + z̄ with the rack centred."""
        def residual(x):
            return self.residual(x[0:6], x[6], 0.0) + [x[2] - (self.centre[2] + zbar)]
        x = newton(residual, guess)
        return x[6], x[0:6]

    def rack(self, steer, guess):
        def residual(x):
            return self.residual(x[0:6], 0.0, x[6]) + [x[5] - steer]
        x = newton(residual, guess)
        return x[6], x[0:6]

    def pose(self, lower_angle, rack, guess):
        return newton(lambda x: self.residual(x, lower_angle, rack), guess)

    def solve(self, zbars, steers):
        """poses[i][j], θ(z̄_i), u(δ_j) by continuation from the design position."""
        angles, starts = [None] * len(zbars), [None] * len(zbars)
        c = outward(zbars)[0]
        for i in outward(zbars):
            n = c if i == c else (i - 1 if i > c else i + 1)
            guess = self.design + [0.0] if i == c else starts[n] + [angles[n]]
            angles[i], starts[i] = self.lower_angle(zbars[i], guess)
        racks, rack_poses = [None] * len(steers), [None] * len(steers)
        cs = outward(steers)[0]
        for j in outward(steers):
            n = cs if j == cs else (j - 1 if j > cs else j + 1)
            guess = self.design + [0.0] if j == cs else rack_poses[n] + [racks[n]]
            if self.steered:
                racks[j], rack_poses[j] = self.rack(steers[j], guess)
            else:  # no rack: the toe link is fixed to the body
                racks[j], rack_poses[j] = 0.0, list(self.design)
        poses = [[None] * len(steers) for _ in zbars]
        for i in outward(zbars):
            for j in outward(steers):
                guess = starts[i] if j == cs else poses[i][j - 1 if j > cs else j + 1]
                poses[i][j] = self.pose(angles[i], racks[j], guess)
        return poses, angles, racks

    def derivative(self, f, h=1e-5):
        """d f(pose, θ) / d z̄ at design, zero steer (central difference)."""
        ap, pp = self.lower_angle(h, self.design + [0.0])
        am, pm = self.lower_angle(-h, self.design + [0.0])
        return (f(pp, ap) - f(pm, am)) / (2 * h)


FRONT = Corner(mcpherson_residual, F_WHEEL_CENTRE, True)
REAR = Corner(multilink_residual, R_WHEEL_CENTRE, False)


def contact_y(pose, centre_height):
    """Lateral position of the contact point below the wheel centre (loaded radius = the
    design wheel-centre height): y_wc + r sin(ax), the knuckle's -z axis to the ground."""
    return pose[1] + centre_height * math.sin(pose[3])


def roll_centre(corner, half_track, centre_height):
    """Kinematic roll-centre height h = (t/2)(dy_c/dz̄) (left wheel): the line from the contact point
    through the front-view instant centre crosses the centre plane at that height (the
    contact point moves perpendicular to that line)."""
    return half_track * corner.derivative(lambda p, a: contact_y(p, centre_height))


def com_lever(corner, offset):
    """d z / d z̄ of a knuckle point `offset` inboard of the wheel centre (its COM)."""
    c = corner.centre
    point = (c[0], c[1] - offset, c[2])
    return corner.derivative(lambda p, a: knuckle_point(p, c, point)[2])


def camber_toe(pose):
    r = cardan(pose[3], pose[4], pose[5])
    spin, heading = (r[0][1], r[1][1], r[2][1]), (r[0][0], r[1][0], r[2][0])
    return -math.degrees(math.asin(spin[2])), -math.degrees(math.atan2(heading[1], heading[0]))


def kinematic_summary(name, zbars, poses, j0):
    i0 = min(range(len(zbars)), key=lambda i: abs(zbars[i]))
    design = poses[i0][j0]
    lines = [name + ", left side (right mirrors), steer 0:",
             "  zbar[mm]  camber[deg]  toe-in[deg]  track chg[mm]"]
    for i, z in enumerate(zbars):
        if abs(round(z * 1000)) % 40 == 0 and abs(z) < 0.1001:
            cam, toe = camber_toe(poses[i][j0])
            lines.append("  %8.0f  %11.3f  %11.3f  %13.2f" % (
                1000 * z, cam, toe, 2000 * (poses[i][j0][1] - design[1])))
    cp, tp = camber_toe(poses[i0 + 1][j0])
    cm, tm = camber_toe(poses[i0 - 1][j0])
    dz = zbars[i0 + 1] - zbars[i0 - 1]
    lines.append("  camber gain %.3f deg/100 mm, bump steer %.3f deg toe-in/100 mm" % (
        (cp - cm) / dz * 0.1, (tp - tm) / dz * 0.1))
    return lines


def mirrored_rows(zbars, steers, poses):
    left, right = [], []
    n = len(steers)
    for i, z in enumerate(zbars):
        for j, d in enumerate(steers):
            p = poses[i][j]
            q = poses[i][n - 1 - j]  # right(z̄, δ) = S left(z̄, -δ)
            lead = (z, d) if n > 1 else (z,)
            left.append(lead + tuple(p))
            right.append(lead + (q[0], -q[1], q[2], -q[3], q[4], -q[5]))
    return left, right


def wheel_steer(swa, side, kingpin_track):
    """As truck_steering.wheel_steer: mean δ = SWA / ratio plus ACKERMANN_PERCENT of the
    difference to full Ackermann about the rear axle."""
    mean = swa / P.STEERING_RATIO
    t = math.tan(mean)
    full = math.atan2(P.WHEELBASE * t, P.WHEELBASE - side * 0.5 * kingpin_track * t)
    return mean + P.ACKERMANN_PERCENT * (full - mean)


def stops(d, jounce_gap, rebound_gap):
    """Jounce (F > 0) and rebound (F < 0) rubber stops, F = k1 u + k2 u², u a softplus ramp."""
    uj = BUMP_SOFTNESS * softplus((d - jounce_gap) / BUMP_SOFTNESS)
    ur = BUMP_SOFTNESS * softplus((-d - rebound_gap) / BUMP_SOFTNESS)
    return (P.BUMP_K1 * uj + P.BUMP_K2 * uj * uj) - (P.BUMP_K1 * ur + P.BUMP_K2 * ur * ur)


def damper(v, low):
    """The truck's digressive shape (rebound 1.4, bump 0.6 of the symmetric curve)."""
    high = P.DAMPER_HIGH_FRACTION * low
    symmetric = high * v + (low - high) * P.DAMPER_KNEE * math.tanh(v / P.DAMPER_KNEE)
    return symmetric * (1.0 - 0.40 * math.tanh(v / 0.05))


def derived():
    """Every number of car.yaml that follows from the parameters and the kinematics."""
    d = {}
    d["front_spring_mr"] = -FRONT.derivative(lambda p, a: strut_length(p))
    d["rear_spring_mr"] = REAR.derivative(lambda p, a: rear_seat_height(a))
    d["front_rc"] = roll_centre(FRONT, P.TRACK_FRONT / 2.0, P.FRONT_WHEEL_CENTRE_HEIGHT)
    d["rear_rc"] = roll_centre(REAR, P.TRACK_REAR / 2.0, P.REAR_WHEEL_CENTRE_HEIGHT)
    lever_f = com_lever(FRONT, P.KNUCKLE_COM_INBOARD)
    lever_r = com_lever(REAR, P.KNUCKLE_COM_INBOARD)
    d["front_unsprung_weight"] = (P.MASS_WHEEL_FRONT + P.MASS_KNUCKLE_FRONT * lever_f) * P.G
    d["rear_unsprung_weight"] = (P.MASS_WHEEL_REAR + P.MASS_CARRIER_REAR * lever_r) * P.G
    for axle, mr, load, kw in (("front", d["front_spring_mr"], P.FRONT_WHEEL_LOAD,
                                P.WHEEL_RATE_FRONT),
                               ("rear", d["rear_spring_mr"], P.REAR_WHEEL_LOAD,
                                P.WHEEL_RATE_REAR)):
        d[axle + "_spring_rate"] = kw / mr ** 2
        d[axle + "_spring_preload"] = (load - d[axle + "_unsprung_weight"]) / mr
    # Roll: phi/ay = m_s g h' / (K_f + K_r - m_s g h') [rad/g] (Gillespie eq. 8-?; README),
    # K_i = K_s,i K_t,i / (K_s,i + K_t,i) axle roll rates with the tyres in series.
    x_s = -P.CHASSIS_COM_X / P.WHEELBASE  # fraction of the wheelbase behind the front axle
    h_axis = d["front_rc"] + x_s * (d["rear_rc"] - d["front_rc"])
    h1 = P.CHASSIS_COM_Z - h_axis
    w = P.MASS_CHASSIS * P.G * h1
    total = w / math.radians(P.ROLL_GRADIENT_TARGET) + w
    kt_f = P.TYRE_VERTICAL_STIFFNESS * P.TRACK_FRONT ** 2 / 2.0
    kt_r = P.TYRE_VERTICAL_STIFFNESS * P.TRACK_REAR ** 2 / 2.0
    k_f, k_r = P.FRONT_ROLL_SHARE * total, (1.0 - P.FRONT_ROLL_SHARE) * total
    ks_f, ks_r = k_f * kt_f / (kt_f - k_f), k_r * kt_r / (kt_r - k_r)
    springs_f = P.WHEEL_RATE_FRONT * P.TRACK_FRONT ** 2 / 2.0
    springs_r = P.WHEEL_RATE_REAR * P.TRACK_REAR ** 2 / 2.0
    # A bar of rate k and r = mr / L adds k r² t² of roll stiffness (models/README.md).
    for axle, ks, springs, t, lever, bmr in (
            ("front", ks_f, springs_f, P.TRACK_FRONT, P.FRONT_BAR_LEVER_ARM,
             P.FRONT_BAR_MOTION_RATIO),
            ("rear", ks_r, springs_r, P.TRACK_REAR, P.REAR_BAR_LEVER_ARM,
             P.REAR_BAR_MOTION_RATIO)):
        d[axle + "_roll_springs"] = springs
        d[axle + "_roll_bar"] = ks - springs
        d[axle + "_bar_rate"] = (ks - springs) / ((bmr / lever) ** 2 * t ** 2)
    d["h1"] = h1
    d["no_bar_gradient"] = math.degrees(
        w / (springs_f * kt_f / (springs_f + kt_f) + springs_r * kt_r / (springs_r + kt_r) - w))
    d["front_damper"] = (2 * P.DAMPING_RATIO * math.sqrt(P.WHEEL_RATE_FRONT
                                                         * P.SPRUNG_CORNER_FRONT)
                         / d["front_spring_mr"] ** 2)
    d["rear_damper"] = (2 * P.DAMPING_RATIO * math.sqrt(P.WHEEL_RATE_REAR * P.SPRUNG_CORNER_REAR)
                        / d["rear_spring_mr"] ** 2)
    return d


def kingpin_track():
    k = sub(F_TOP_MOUNT, F_LOWER_BALL_JOINT)
    t = -F_LOWER_BALL_JOINT[2] / k[2]
    ground = add(F_LOWER_BALL_JOINT, scale(t, k))
    return 2 * ground[1], 1000 * (F_WHEEL_CENTRE[1] - ground[1]), 1000 * (ground[0])


def main():
    out = tables_dir()
    d = derived()
    gen = "generated by models/tools/make_car_tables.py (do not edit): "
    frame = ("x y z [m] ax ay az [rad] = knuckle frame in the chassis frame (Cardan x-y-z); "
             "see models/README.md")
    zf, sf = grid(*F_ZBAR_RANGE), grid(*F_STEER_RANGE)
    poses, _, _ = FRONT.solve(zf, sf)
    left, right = mirrored_rows(zf, sf, poses)
    for side, rows in (("fl", left), ("fr", right)):
        write_table(os.path.join(out, "car_front_%s.csv" % ("left" if side == "fl" else "right")),
                    [gen + "McPherson strut kinematics solved by Newton per grid point",
                     "zbar = lower-arm travel as wheel-centre vertical travel at zero steer [m]; "
                     "steer = wheel steer angle (az at zbar = 0) [rad]; " + frame],
                    ["zbar_" + side, "steer_" + side, "x", "y", "z", "ax", "ay", "az"], rows)
    lines = kinematic_summary("front McPherson", zf, poses, len(sf) // 2)
    zr = grid(*R_ZBAR_RANGE)
    rposes, _, _ = REAR.solve(zr, [0.0])
    left, right = mirrored_rows(zr, [0.0], rposes)
    for side, rows in (("rl", left), ("rr", right)):
        write_table(os.path.join(out, "car_rear_%s.csv" % ("left" if side == "rl" else "right")),
                    [gen + "multi-link rear (two-wishbone equivalent + toe link) by Newton",
                     "zbar = lower-arm travel as wheel-centre vertical travel [m]; " + frame],
                    ["zbar_" + side, "x", "y", "z", "ax", "ay", "az"], rows)
    lines += kinematic_summary("rear multi-link", zr, rposes, 0)
    track, scrub, trail = kingpin_track()
    swas = grid(-P.STEERING_WHEEL_RANGE, P.STEERING_WHEEL_RANGE, 321)
    for name, signal, side in (("car_steer_left.csv", "steer_fl", 1.0),
                               ("car_steer_right.csv", "steer_fr", -1.0)):
        write_table(os.path.join(out, name),
                    [gen + "overall ratio %.0f:1, %.0f%% Ackermann, wheelbase %.3f m, kingpin "
                     "track %.3f m" % (P.STEERING_RATIO, 100 * P.ACKERMANN_PERCENT, P.WHEELBASE,
                                       track),
                     "steering_wheel_angle [rad], positive = left; wheel steer angle [rad]"],
                    ["steering_wheel_angle", signal],
                    [(s, wheel_steer(s, side, track)) for s in swas])
    laws = [
        ("car_front_bumpstop.csv", "deflection", (-0.25, 0.25, 251),
         lambda x: stops(x, P.FRONT_BUMP_GAP, P.FRONT_REBOUND_GAP),
         "front stops on the wheel travel: jounce from +%.0f mm, rebound from -%.0f mm" % (
             1000 * P.FRONT_BUMP_GAP, 1000 * P.FRONT_REBOUND_GAP)),
        ("car_rear_bumpstop.csv", "deflection", (-0.25, 0.25, 251),
         lambda x: stops(x, P.REAR_BUMP_GAP, P.REAR_REBOUND_GAP),
         "rear stops on the wheel travel: jounce from +%.0f mm, rebound from -%.0f mm" % (
             1000 * P.REAR_BUMP_GAP, 1000 * P.REAR_REBOUND_GAP)),
        ("car_front_damper.csv", "velocity", (-2.5, 2.5, 501),
         lambda v: damper(v, d["front_damper"]),
         "front damper at the damper (velocity = %.4f zbar rate), F > 0 in bump" %
         d["front_spring_mr"]),
        ("car_rear_damper.csv", "velocity", (-2.5, 2.5, 501),
         lambda v: damper(v, d["rear_damper"]),
         "rear damper at the damper (velocity = %.4f zbar rate), F > 0 in bump" %
         d["rear_spring_mr"]),
    ]
    for name, variable, axis, law, description in laws:
        write_table(os.path.join(out, name),
                    [gen + description, "SI units; force > 0 in compression (jounce)"],
                    [variable, "force"], [(x, law(x)) for x in grid(*axis)])
    print("mass: chassis %.1f kg, unsprung %.1f kg; chassis COM [%.5f, 0, %.5f]" % (
        P.MASS_CHASSIS, P.MASS_UNSPRUNG, P.CHASSIS_COM_X, P.CHASSIS_COM_Z))
    print("loads: front tyre %.2f N, rear tyre %.2f N; wheel centres %.5f / %.5f m" % (
        P.FRONT_WHEEL_LOAD, P.REAR_WHEEL_LOAD, P.FRONT_WHEEL_CENTRE_HEIGHT,
        P.REAR_WHEEL_CENTRE_HEIGHT))
    print("wheel rates %.0f / %.0f N/m (sprung corners %.1f / %.1f kg)" % (
        P.WHEEL_RATE_FRONT, P.WHEEL_RATE_REAR, P.SPRUNG_CORNER_FRONT, P.SPRUNG_CORNER_REAR))
    for key in sorted(d):
        print("  %-22s %.6f" % (key, d[key]))
    print("kingpin track at the ground %.4f m, scrub radius %.1f mm, trail %.1f mm" % (
        track, scrub, trail))
    print("\n".join(lines))
    for swa_deg in (90, 360):
        s = math.radians(swa_deg)
        print("  SWA %d deg: left %.3f deg, right %.3f deg" % (
            swa_deg, math.degrees(wheel_steer(s, 1.0, track)),
            math.degrees(wheel_steer(s, -1.0, track))))


if __name__ == "__main__":
    main()
