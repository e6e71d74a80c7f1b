"""Force-law tables of the truck's suspension (seed §II-D: springs and dampers as tables of
force against deflection and deflection rate), written to models/tables/:

  truck_front_spring.csv      deflection,force   coil spring at the spring (mr 0.65), progressive
  truck_front_bumpstop.csv    deflection,force   jounce and rebound stops on the wheel travel
  truck_front_damper.csv      velocity,force     one front damper at the damper (mr 0.65)
  truck_rear_spring.csv       deflection,force   both leaves in heave (z̄_ra), main + helper leaf
  truck_rear_bumpstop.csv     deflection,force   both rear stops in heave (z̄_ra)
  truck_rear_bumpstop_roll.csv deflection,force  rear stops in roll (ᾱ_ra, mr = stop half-track)
  truck_rear_damper.csv       velocity,force     both rear dampers in heave (z̄_ra, mr 0.95)
  truck_rear_damper_roll.csv  velocity,force     the rear dampers in roll (ᾱ_ra, mr 0.95 x 0.55)

Sign convention of vdyn's coordinate elements (DESIGN §3): deflection = mr q, Q_q -= mr F, so
F > 0 in compression / jounce pushes the coordinate back. Every curve is smooth (C∞: softplus
and tanh blends), because the tables are interpolated by natural cubic splines, which ring on
kinks. Ranges are generous: outside them a table clamps.

Splitting the two rear dampers (and stops) into a heave element on z̄_ra and a roll element on
ᾱ_ra is exact for linear laws; for the nonlinear laws it superposes heave and roll, which is
the usual approximation of a rigid-axle macro model with coordinate elements.

Standard library only; deterministic. Run: python3 truck_force_laws.py
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import truck_params as P  # noqa: E402
from table_csv import grid, tables_dir, write_table  # noqa: E402

SPRING_GRID = (-0.20, 0.20, 161)  # m, 2.5 mm steps
BUMP_GRID = (-0.25, 0.25, 251)  # m, 2 mm steps (the stops' softplus scale is 4 mm)
DAMPER_GRID = (-2.5, 2.5, 501)  # m/s, 0.01 m/s steps (the asymmetry switches over 0.05 m/s)


def softplus(x):
    """ln(1 + e^x), evaluated without overflow: a smooth ramp max(x, 0)."""
    return max(x, 0.0) + math.log1p(math.exp(-abs(x)))


def progressive_spring(d, preload, rate, added_rate, start, width):
    """F(d) = F0 + k d + Δk w [softplus((d - d1)/w) - softplus(-d1/w)]: rate k, rising
    smoothly by Δk around deflection d1, and F(0) = F0 exactly."""
    return (preload + rate * d
            + added_rate * width * (softplus((d - start) / width) - softplus(-start / width)))


def stop_engagement(d, gap):
    """How far the stop is compressed: a softplus ramp, 0 within the gap (below 1e-10 m at
    the design position), d - gap beyond it."""
    return P.BUMP_SOFTNESS * softplus((d - gap) / P.BUMP_SOFTNESS)


def bump_stops(d, jounce_gap, rebound_gap, k1, k2):
    """Jounce stop (F > 0) beyond +jounce_gap and rebound stop (F < 0) beyond -rebound_gap,
    each F = k1 u + k2 u² of its engagement u (progressive rubber)."""
    uj = stop_engagement(d, jounce_gap)
    ur = stop_engagement(-d, rebound_gap)
    return (k1 * uj + k2 * uj * uj) - (k1 * ur + k2 * ur * ur)


def damper(v, low, high, knee):
    """Digressive damper with rebound stiffer than bump: the symmetric curve
    F_s = c_hi v + (c_lo - c_hi) v_k tanh(v / v_k) scaled by (1 - a tanh(v / v_a)): × (1 - a)
    in bump (v > 0), × (1 + a) in rebound, smoothly through v = 0 where the slope is c_lo."""
    symmetric = high * v + (low - high) * knee * math.tanh(v / knee)
    return symmetric * (1.0 - P.DAMPER_ASYMMETRY * math.tanh(v / P.DAMPER_ASYMMETRY_SCALE))


def front_spring(d):
    return progressive_spring(d, P.FRONT_SPRING_PRELOAD, P.FRONT_SPRING_RATE,
                              P.FRONT_SPRING_PROGRESSION * P.FRONT_SPRING_RATE,
                              P.FRONT_SPRING_PROGRESSION_START, P.FRONT_SPRING_PROGRESSION_WIDTH)


def front_bump(d):
    return bump_stops(d, P.FRONT_BUMP_GAP, P.FRONT_REBOUND_GAP, P.FRONT_BUMP_K1, P.FRONT_BUMP_K2)


def front_damper(v):
    return damper(v, P.FRONT_DAMPER_LOW, P.FRONT_DAMPER_HIGH, P.FRONT_DAMPER_KNEE)


def rear_spring(d):
    """Both leaves in heave: twice one side's main leaf plus its helper."""
    return progressive_spring(d, P.REAR_SPRING_PRELOAD, 2.0 * P.REAR_LEAF_RATE,
                              2.0 * P.REAR_HELPER_RATE, P.REAR_HELPER_START, P.REAR_HELPER_WIDTH)


def rear_bump_one(d):
    return bump_stops(d, P.REAR_BUMP_GAP, P.REAR_REBOUND_GAP, P.REAR_BUMP_K1, P.REAR_BUMP_K2)


def rear_bump(d):
    return 2.0 * rear_bump_one(d)


def rear_bump_roll(d):
    """In roll by ᾱ one stop sees +d and the other -d (d = half-track ᾱ): the roll moment is
    half-track [F(d) - F(-d)], so the table is F(d) - F(-d) with mr = half-track."""
    return rear_bump_one(d) - rear_bump_one(-d)


def rear_damper_one(v):
    return damper(v, P.REAR_DAMPER_LOW, P.REAR_DAMPER_HIGH, P.REAR_DAMPER_KNEE)


def rear_damper(v):
    return 2.0 * rear_damper_one(v)


def rear_damper_roll(v):
    return rear_damper_one(v) - rear_damper_one(-v)


TABLES = [
    ("truck_front_spring.csv", "deflection", SPRING_GRID, front_spring,
     "front coil spring at the spring (deflection = 0.65 zbar): preload %.1f N, rate %.0f N/m "
     "+40%% from 30 mm" % (P.FRONT_SPRING_PRELOAD, P.FRONT_SPRING_RATE)),
    ("truck_front_bumpstop.csv", "deflection", BUMP_GRID, front_bump,
     "front bump stop on the wheel travel: jounce stop from +70 mm, rebound stop from -80 mm"),
    ("truck_front_damper.csv", "velocity", DAMPER_GRID, front_damper,
     "front damper at the damper (velocity = 0.65 zbar rate), F > 0 in bump: digressive, "
     "rebound/bump 2.33"),
    ("truck_rear_spring.csv", "deflection", SPRING_GRID, rear_spring,
     "rear leaf springs in heave (both sides, deflection = zbar_ra): preload %.1f N, "
     "2 x %.0f N/m + helper leaves 2 x %.0f N/m from +40 mm" % (
         P.REAR_SPRING_PRELOAD, P.REAR_LEAF_RATE, P.REAR_HELPER_RATE)),
    ("truck_rear_bumpstop.csv", "deflection", BUMP_GRID, rear_bump,
     "rear bump stops in heave (both sides, deflection = zbar_ra): from +70 mm / -90 mm"),
    ("truck_rear_bumpstop_roll.csv", "deflection", BUMP_GRID, rear_bump_roll,
     "rear bump stops in roll (deflection = 0.52 alpha_ra): F(d) - F(-d) of one side's stops"),
    ("truck_rear_damper.csv", "velocity", DAMPER_GRID, rear_damper,
     "rear dampers in heave (both, velocity = 0.95 zbar_ra rate), F > 0 in bump"),
    ("truck_rear_damper_roll.csv", "velocity", DAMPER_GRID, rear_damper_roll,
     "rear dampers in roll (velocity = 0.5225 alpha_ra rate): F(v) - F(-v) of one damper"),
]


def main():
    out = tables_dir()
    for name, variable, axis, law, description in TABLES:
        xs = grid(*axis)
        rows = [(x, law(x)) for x in xs]
        write_table(os.path.join(out, name),
                    ["generated by models/tools/truck_force_laws.py (do not edit): " + description,
                     "SI units; force > 0 in compression (jounce); see models/README.md"],
                    [variable, "force"], rows)
    h = 1e-6
    mr = P.FRONT_MOTION_RATIO
    rate = lambda f, d: (f(d + h) - f(d - h)) / (2 * h)  # noqa: E731
    print("front wheel rate at design %.0f N/m, at +60 mm %.0f N/m (mr² k)" % (
        mr * mr * rate(front_spring, 0.0), mr * mr * rate(front_spring, mr * 0.06)))
    print("front wheel force at design %.1f N (= tyre load - unsprung weight on z̄ %.1f N)" % (
        mr * front_spring(0.0), P.FRONT_WHEEL_LOAD - P.FRONT_UNSPRUNG_GENERALISED_WEIGHT))
    print("front bump stop: F(0) = %.2e N, F(+100 mm) = %.0f N, F(-100 mm) = %.0f N" % (
        front_bump(0.0), front_bump(0.1), front_bump(-0.1)))
    print("front damper at the damper: +0.1 m/s %.0f N, -0.1 m/s %.0f N, +1 m/s %.0f N, "
          "-1 m/s %.0f N" % tuple(front_damper(v) for v in (0.1, -0.1, 1.0, -1.0)))
    print("rear heave rate at design %.0f N/m, at +80 mm %.0f N/m; F(0) = %.1f N" % (
        rate(rear_spring, 0.0), rate(rear_spring, 0.08), rear_spring(0.0)))
    print("rear damper (one): +0.1 m/s %.0f N, -0.1 m/s %.0f N, +1 m/s %.0f N, -1 m/s %.0f N" %
          tuple(rear_damper_one(v) for v in (0.1, -0.1, 1.0, -1.0)))


if __name__ == "__main__":
    main()
