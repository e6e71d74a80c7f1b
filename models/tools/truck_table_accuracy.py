"""How well the truck's tables represent their exact functions once interpolated the way vdyn
does (natural cubic splines, tensor-product in two variables; DESIGN §3): the largest error
of the value and of the first derivative at the midpoints between grid points, where a
spline is worst. A check of the grid sizes, not part of the build.

Run: python3 models/tools/truck_table_accuracy.py
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import truck_force_laws as F  # noqa: E402
import truck_front_kinematics as K  # noqa: E402
import truck_rear_axle as R  # noqa: E402
import truck_steering as S  # noqa: E402
from table_csv import grid  # noqa: E402


def natural_spline_second_derivatives(h, y):
    """Second derivatives of the natural cubic spline through y on a uniform grid of step h
    (tridiagonal solve, M_0 = M_n = 0)."""
    n = len(y)
    m = [0.0] * n
    if n < 3:
        return m
    a = [1.0] * (n - 2)
    b = [4.0] * (n - 2)
    c = [1.0] * (n - 2)
    d = [6.0 * (y[i + 1] - 2 * y[i] + y[i - 1]) / (h * h) for i in range(1, n - 1)]
    for i in range(1, n - 2):
        w = a[i] / b[i - 1]
        b[i] -= w * c[i - 1]
        d[i] -= w * d[i - 1]
    x = [0.0] * (n - 2)
    x[-1] = d[-1] / b[-1]
    for i in range(n - 4, -1, -1):
        x[i] = (d[i] - c[i] * x[i + 1]) / b[i]
    m[1:n - 1] = x
    return m


def spline_eval(x0, h, y, m, x):
    """Value and first derivative of the natural spline at x (inside the grid)."""
    i = min(max(int((x - x0) // h), 0), len(y) - 2)
    t = (x - (x0 + i * h)) / h
    a, b = 1 - t, t
    value = a * y[i] + b * y[i + 1] + ((a ** 3 - a) * m[i] + (b ** 3 - b) * m[i + 1]) * h * h / 6
    slope = ((y[i + 1] - y[i]) / h
             + ((1 - 3 * a * a) * m[i] + (3 * b * b - 1) * m[i + 1]) * h / 6)
    return value, slope


def one_dimensional(name, axis, law):
    xs = grid(*axis)
    h = xs[1] - xs[0]
    ys = [law(x) for x in xs]
    m = natural_spline_second_derivatives(h, ys)
    worst_v = worst_d = 0.0
    scale_v = max(abs(v) for v in ys)
    scale_d = 0.0
    for k in range(len(xs) - 1):
        x = xs[k] + 0.5 * h
        v, d = spline_eval(xs[0], h, ys, m, x)
        e = 1e-6 * h
        exact_d = (law(x + e) - law(x - e)) / (2 * e)
        scale_d = max(scale_d, abs(exact_d))
        worst_v = max(worst_v, abs(v - law(x)))
        worst_d = max(worst_d, abs(d - exact_d))
    print("%-28s value %.2e (of %.3g), slope %.2e (of %.3g)" % (
        name, worst_v, scale_v, worst_d, scale_d))


def two_dimensional(name, axes, function, outputs):
    """Tensor-product natural spline of function(u, v) -> tuple, checked at cell centres."""
    us, vs = grid(*axes[0]), grid(*axes[1])
    hu, hv = us[1] - us[0], vs[1] - vs[0]
    values = [[function(u, v) for v in vs] for u in us]
    worst = [0.0] * len(outputs)
    for i in range(0, len(us) - 1, 2):
        for j in range(0, len(vs) - 1, 2):
            u, v = us[i] + 0.5 * hu, vs[j] + 0.5 * hv
            exact = function(u, v)
            for k in range(len(outputs)):
                column = []
                for row in values:
                    y = [p[k] for p in row]
                    m = natural_spline_second_derivatives(hv, y)
                    column.append(spline_eval(vs[0], hv, y, m, v)[0])
                m = natural_spline_second_derivatives(hu, column)
                got = spline_eval(us[0], hu, column, m, u)[0]
                worst[k] = max(worst[k], abs(got - exact[k]))
    print("%-28s " % name + ", ".join("%s %.1e" % (o, w) for o, w in zip(outputs, worst)))


def main():
    print("largest spline error at grid midpoints (SI units):")
    one_dimensional("front spring", F.SPRING_GRID, F.front_spring)
    one_dimensional("front bump stop", F.BUMP_GRID, F.front_bump)
    one_dimensional("front damper", F.DAMPER_GRID, F.front_damper)
    one_dimensional("rear spring", F.SPRING_GRID, F.rear_spring)
    one_dimensional("rear bump stop", F.BUMP_GRID, F.rear_bump)
    one_dimensional("rear damper", F.DAMPER_GRID, F.rear_damper)
    one_dimensional("steer left", S.SWA_GRID, lambda s: S.wheel_steer(s, 1.0))
    two_dimensional("rear axle", (R.ZBAR_RANGE, R.ROLL_RANGE), R.axle_frame,
                    ["x", "y", "z", "ax", "ay", "az"])
    # the front linkage, solved afresh at every point from the design pose
    zbars, steers = grid(*K.ZBAR_RANGE), grid(*K.STEER_RANGE)
    poses, angles, racks = K.solve_grid(zbars, steers)
    table = {(i, j): poses[i][j] for i in range(len(zbars)) for j in range(len(steers))}
    hz, hs = zbars[1] - zbars[0], steers[1] - steers[0]
    worst = [0.0] * 6
    for i in range(0, len(zbars) - 1, 3):
        for j in range(0, len(steers) - 1, 3):
            z, d = zbars[i] + 0.5 * hz, steers[j] + 0.5 * hs
            # exact: θ(z) at zero steer, u(δ) at z̄ = 0, then the pose
            theta, start = K.solve_lower_angle(z, poses[i][len(steers) // 2] + [angles[i]])
            rack, _ = K.solve_rack(d, poses[len(zbars) // 2][j] + [racks[j]])
            exact = K.solve_pose(theta, rack, poses[i][j])
            for k in range(6):
                column = []
                for ii in range(len(zbars)):
                    y = [table[(ii, jj)][k] for jj in range(len(steers))]
                    column.append(spline_eval(steers[0], hs, y,
                                              natural_spline_second_derivatives(hs, y), d)[0])
                got = spline_eval(zbars[0], hz, column,
                                  natural_spline_second_derivatives(hz, column), z)[0]
                worst[k] = max(worst[k], abs(got - exact[k]))
    print("%-28s " % "front left knuckle" + ", ".join(
        "%s %.1e" % (o, w) for o, w in zip(["x", "y", "z", "ax", "ay", "az"], worst)))


if __name__ == "__main__":
    main()
