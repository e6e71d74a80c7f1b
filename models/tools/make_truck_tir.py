#!/usr/bin/env python3
"""Derives the truck's tyre (models/tyres/truck_195_75R16C.tir) from the MFeval MF 6.1
example file data/tyres/MagicFormula61_Parameters.tir of this repository (the tyre issue,
item 7; provenance and licence in data/tyres/README.md).

Changes, each for a stated reason (everything else is the source file's):
- UNLOADED_RADIUS 0.349 m: Table 1 of the seed (195/75 R16 C); RIM_RADIUS 0.2032 m (16 in).
- VERTICAL_STIFFNESS 320 kN/m, Q_FZ2 = 0, Q_FCX = Q_FCY = 0: the linear tyre spring the
  truck's ride height was designed with (models/README.md: wheel centres at the loaded radius
  0.349 - Fz/320 kN/m); the tyre element leaves out the Fx/Fy influence on the vertical load.
- LKY so that the cornering stiffness at the front static load 11025.8 N is Table 1's
  1791 N/deg (4.E25 at gamma = 0, nominal pressure).
- QSY1 = 0.009, QSY2..4 = 0, QSY7 = 1, QSY8 = 0: rolling resistance moment
  My = -0.009 R0 Fz at every load and speed, Table 1's coefficient 0.009.
- PHX1, PHX2, PVX1, PVX2 = 0: the source's longitudinal offsets (SVx = 6.8 % of Fz at
  kappa = 0) would push a tyre at standstill; a truck at rest must stay at rest.
- TYRESIDE 'LEFT': the file describes a left tyre; right tyres are its mirror image.
Deterministic: run it again and the output is byte-identical.
"""
import math
import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "../../data/tyres/MagicFormula61_Parameters.tir"))
TARGET = os.path.normpath(os.path.join(HERE, "../tyres/truck_195_75R16C.tir"))

FRONT_STATIC_LOAD = 3267 * 9.81 * 2.563 / 3.725 / 2  # N, models/README.md "Static loads"
CORNERING_STIFFNESS = 1791.0 * 180.0 / math.pi  # N/rad, Table 1 (1791 N/deg)


def value(text, key):
    m = re.search(r"^%s\s*=\s*([-+0-9.eE]+)" % key, text, re.M)
    return float(m.group(1))


def main():
    text = open(SOURCE).read()
    fz0 = value(text, "FNOMIN") * value(text, "LFZO")
    pky1, pky2, pky4 = value(text, "PKY1"), value(text, "PKY2"), value(text, "PKY4")
    kya = pky1 * fz0 * math.sin(pky4 * math.atan(FRONT_STATIC_LOAD / (pky2 * fz0)))
    lky = CORNERING_STIFFNESS / abs(kya)
    changes = {
        "TYRESIDE": "'LEFT'",
        "UNLOADED_RADIUS": "0.349",
        "RIM_RADIUS": "0.2032",
        "VERTICAL_STIFFNESS": "320000",
        "Q_FZ2": "0",
        "Q_FCX": "0",
        "Q_FCY": "0",
        "LKY": "%.12f" % lky,
        "QSY1": "0.009",
        "QSY2": "0",
        "QSY3": "0",
        "QSY4": "0",
        "QSY7": "1",
        "QSY8": "0",
        "PHX1": "0",
        "PHX2": "0",
        "PVX1": "0",
        "PVX2": "0",
    }
    out = []
    done = set()
    for line in text.splitlines():
        m = re.match(r"^([A-Z_0-9]+)(\s*=\s*)(\S+)(.*)$", line)
        if m and m.group(1) in changes:
            key = m.group(1)
            line = "%s%s%s    $ vdyn truck (was %s)" % (key, m.group(2), changes[key], m.group(3))
            done.add(key)
        out.append(line)
    missing = set(changes) - done
    if missing:
        raise SystemExit("keys not found in the source: %s" % sorted(missing))
    # The header names the source as it was named when the file was first derived (a folder
    # outside the repository, now data/tyres/); it is kept verbatim so that the output stays
    # byte-identical and the generated modules' fingerprint of the tyre file does not change.
    header = (
        "$ vdyn: derived by models/tools/make_truck_tir.py from "
        "shared/data/tires/MagicFormula61_Parameters.tir for the seed's truck (Table 1); "
        "changed keys are marked 'vdyn truck'"
    )
    with open(TARGET, "w") as f:
        f.write(header + "\n" + "\n".join(out) + "\n")
    print("LKY = %.12f (Kya at %.1f N: %.1f N/rad before scaling)" % (lky, FRONT_STATIC_LOAD, kya))


if __name__ == "__main__":
    main()
