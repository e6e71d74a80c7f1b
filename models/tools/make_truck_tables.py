"""Regenerates every models/tables/truck_*.csv (deterministic, standard library only) and prints
the summaries quoted in models/README.md.

Run from anywhere: python3 models/tools/make_truck_tables.py
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import truck_force_laws  # noqa: E402
import truck_front_kinematics  # noqa: E402
import truck_params  # noqa: E402
import truck_rear_axle  # noqa: E402
import truck_steering  # noqa: E402

if __name__ == "__main__":
    print(truck_params.report())
    truck_front_kinematics.main()
    truck_rear_axle.main()
    truck_force_laws.main()
    truck_steering.main()
