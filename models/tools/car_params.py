"""Parameters of models/car.yaml: a ~1500 kg front-engined, front-wheel-drive C-segment
hatchback (VW Golf VII / Ford Focus III class), McPherson front, multi-link rear.

Every generator of the car's tables imports its numbers from here; models/README.md
("The passenger car") gives the reasoning line of each. Axes ISO 8855 (x forward, y left,
z up), SI units, radians. The chassis frame origin is on the ground below the front axle
centre with the car at design ride height at rest on its tyres (as the truck's).
"""

import math

G = 9.81  # m/s², as the YAML's gravity

# --- Published class data (C-segment hatchback, 1.4 l petrol, test mass) ------------------
TEST_MASS = 1500.0  # kg: kerb ~1300 kg + driver 75 kg + ~125 kg of passenger and luggage
WHEELBASE = 2.637  # m (Golf VII 2.637 m; Focus III 2.648 m)
FRONT_WEIGHT_FRACTION = 0.60  # front-engined FWD hatch: 60-63 % front at kerb, ~60 % loaded
FRONT_AXLE_TO_COG = (1.0 - FRONT_WEIGHT_FRACTION) * WHEELBASE  # m, 1.0548
COG_HEIGHT = 0.55  # m above the ground (measured C-segment hatches: 0.52-0.58 m)
TRACK_FRONT = 1.549  # m (Golf VII)
TRACK_REAR = 1.520  # m (Golf VII)
AERO_CD = 0.30  # Golf VII 0.27-0.32
AERO_AREA = 2.19  # m² (Golf VII 2.19 m²)

# --- Tyre: 205/60 R15, Pacejka's book parameter set (models/tyres/car_205_60R15.tir) -----
TYRE_RADIUS = 0.3135  # m, UNLOADED_RADIUS of the file (0.1905 + 0.6 * 0.205 = 0.3135)
TYRE_VERTICAL_STIFFNESS = 200.0e3  # N/m, VERTICAL_STIFFNESS of the file (Q_FZ2 = 0: linear)

# --- Unsprung masses ----------------------------------------------------------------------
# Front wheel (rotating): 15x6 steel rim 7.5 kg + 205/60 R15 tyre 8 kg + vented disc 6.5 kg.
MASS_WHEEL_FRONT = 22.0
WHEEL_FRONT_INERTIA = (0.5, 0.9, 0.5)  # spin 8 x 0.27² + 7.5 x 0.17² + 6.5 x 0.10² = 0.87
# Front knuckle group: knuckle 6, hub and bearing 2.5, caliper 3.5, half the lower arm 2.5,
# half the drive shaft 3, half the strut and spring 4, half the tie rod 0.5 kg.
MASS_KNUCKLE_FRONT = 22.0
KNUCKLE_FRONT_INERTIA = (0.3, 0.3, 0.2)
# Rear wheel: rim 7.5 + tyre 8 + solid disc 4.5 kg.
MASS_WHEEL_REAR = 20.0
WHEEL_REAR_INERTIA = (0.45, 0.8, 0.45)
# Rear carrier: upright 4, hub and bearing 2, caliper 2.5, half the five links 3, half the
# spring and damper 2.5 kg.
MASS_CARRIER_REAR = 14.0
CARRIER_REAR_INERTIA = (0.2, 0.2, 0.15)
KNUCKLE_COM_INBOARD = 0.04  # m, knuckle / carrier COM inboard of the wheel centre

MASS_UNSPRUNG_FRONT_CORNER = MASS_WHEEL_FRONT + MASS_KNUCKLE_FRONT
MASS_UNSPRUNG_REAR_CORNER = MASS_WHEEL_REAR + MASS_CARRIER_REAR
MASS_UNSPRUNG = 2.0 * (MASS_UNSPRUNG_FRONT_CORNER + MASS_UNSPRUNG_REAR_CORNER)
MASS_CHASSIS = TEST_MASS - MASS_UNSPRUNG

# --- Static loads and the design wheel-centre heights -------------------------------------
FRONT_AXLE_LOAD = TEST_MASS * G * (WHEELBASE - FRONT_AXLE_TO_COG) / WHEELBASE
REAR_AXLE_LOAD = TEST_MASS * G * FRONT_AXLE_TO_COG / WHEELBASE
FRONT_WHEEL_LOAD = FRONT_AXLE_LOAD / 2.0
REAR_WHEEL_LOAD = REAR_AXLE_LOAD / 2.0
FRONT_WHEEL_CENTRE_HEIGHT = TYRE_RADIUS - FRONT_WHEEL_LOAD / TYRE_VERTICAL_STIFFNESS
REAR_WHEEL_CENTRE_HEIGHT = TYRE_RADIUS - REAR_WHEEL_LOAD / TYRE_VERTICAL_STIFFNESS

# --- Chassis (sprung) mass, COM and inertia -----------------------------------------------
# COM: the whole car's CoG less the unsprung moments (unsprung COMs at the wheel centres in x
# and z; the knuckles' inboard offsets cancel left/right).
CHASSIS_COM_X = (TEST_MASS * -FRONT_AXLE_TO_COG
                 - 2.0 * MASS_UNSPRUNG_REAR_CORNER * -WHEELBASE) / MASS_CHASSIS
CHASSIS_COM_Z = (TEST_MASS * COG_HEIGHT
                 - 2.0 * MASS_UNSPRUNG_FRONT_CORNER * FRONT_WHEEL_CENTRE_HEIGHT
                 - 2.0 * MASS_UNSPRUNG_REAR_CORNER * REAR_WHEEL_CENTRE_HEIGHT) / MASS_CHASSIS
# Radii of gyration of a C-segment body: k_x 0.55 m, k_y 1.25 m, k_z 1.28 m (the whole car's
# yaw dynamic index Izz / (m a b) then comes to ~1.0, the usual value).
CHASSIS_INERTIA = (400.0, 2100.0, 2200.0)

# --- Ride: wheel rates from the ride frequencies ------------------------------------------
# Front 1.30 Hz, rear 1.50 Hz (a flat ride: rear faster than front; 1.2-1.5 Hz is the
# comfort-oriented passenger-car range). Ride rate RR = (2 pi f)² m_s per corner, with the
# tyre in series: wheel rate k_w = RR k_t / (k_t - RR).
RIDE_FREQUENCY_FRONT = 1.30
RIDE_FREQUENCY_REAR = 1.50


def wheel_rate(frequency, sprung_corner_mass):
    ride = (2.0 * math.pi * frequency) ** 2 * sprung_corner_mass
    return ride * TYRE_VERTICAL_STIFFNESS / (TYRE_VERTICAL_STIFFNESS - ride)


SPRUNG_CORNER_FRONT = FRONT_WHEEL_LOAD / G - MASS_UNSPRUNG_FRONT_CORNER
SPRUNG_CORNER_REAR = REAR_WHEEL_LOAD / G - MASS_UNSPRUNG_REAR_CORNER
WHEEL_RATE_FRONT = wheel_rate(RIDE_FREQUENCY_FRONT, SPRUNG_CORNER_FRONT)
WHEEL_RATE_REAR = wheel_rate(RIDE_FREQUENCY_REAR, SPRUNG_CORNER_REAR)

# --- Roll: anti-roll bars for a roll gradient of 4.0 deg/g, 65 % of it at the front -------
# (the front-heavy share of a FWD hatch: it makes the car understeer more with lateral
# acceleration). Bar geometry: front bar on the struts (drop link travel 0.95 of the wheel
# travel, lever arm 0.20 m), rear bar on the lower arms (0.60, 0.18 m).
ROLL_GRADIENT_TARGET = 4.0  # deg/g
FRONT_ROLL_SHARE = 0.65
FRONT_BAR_LEVER_ARM = 0.20
FRONT_BAR_MOTION_RATIO = 0.95
REAR_BAR_LEVER_ARM = 0.18
REAR_BAR_MOTION_RATIO = 0.60

# --- Steering ------------------------------------------------------------------------------
STEERING_RATIO = 15.0  # :1 overall on centre (Golf VII 14.1-15.5 progressive; Focus 14.9)
STEERING_WHEEL_RANGE = 8.0  # rad: ±458 deg, ~2.5 turns lock to lock
ACKERMANN_PERCENT = 0.5  # 50 % Ackermann

# --- Dampers (at the damper, digressive as the truck's shape, rebound/bump 2.33) -----------
# ζ ≈ 0.3 of each corner at low speed: c_wheel = 2 ζ sqrt(k_w m_s), c_damper = c_wheel / mr².
DAMPING_RATIO = 0.30
DAMPER_KNEE = 0.13  # m/s: digressive above
DAMPER_HIGH_FRACTION = 0.35  # high-speed slope over the low-speed one

# --- Stops (on the wheel travel; progressive rubber, as the truck's law) ------------------
FRONT_BUMP_GAP, FRONT_REBOUND_GAP = 0.070, 0.090  # m of wheel travel free from design
REAR_BUMP_GAP, REAR_REBOUND_GAP = 0.075, 0.090
BUMP_K1, BUMP_K2 = 8.0e4, 4.0e6  # N/m, N/m²: F(+30 mm engaged) = 6.0 kN
