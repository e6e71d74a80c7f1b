"""Parameters of the seed's light truck (Parra et al., IEEE Access 2020, Table 1) and the
plausible Iveco Daily 35C-class values that fill in what Table 1 does not publish.

Every other generator in this folder imports its numbers from here, and `check_truck.py`
checks models/truck.yaml against the quantities derived here, so the YAML, the tables and
models/README.md cannot drift apart. Run `python3 truck_params.py` to print the static-load
and preload arithmetic that models/README.md quotes.

Axes: ISO 8855 (x forward, y left, z up), SI units, radians. The chassis frame origin is on
the ground plane below the front axle centre, with the vehicle at design ride height at rest
on its tyres; so the front wheel centres are at x = 0 and the rear axle centre at
x = -WHEELBASE.
"""

G = 9.81  # m/s², as the YAML's gravity

# --- Table 1 of the seed -------------------------------------------------------------------
TEST_MASS = 3267.0  # kg, "Mass (test condition)"
WHEELBASE = 3.725  # m
FRONT_AXLE_TO_COG = 1.162  # m, "Front Axle Distance to CoG"
COG_HEIGHT = 0.716  # m, above the ground
TRACK_FRONT = 1.745  # m
TRACK_REAR = 1.545  # m, between the centres of the rear dual pairs
TYRE_RADIUS = 0.349  # m, unloaded (195/75 R16 C: 0.2032 + 0.75 * 0.195 = 0.3495)
AERO_AREA = 3.8  # m², "Frontal Area"
AERO_CD = 0.7

# --- Tyre vertical stiffness (only to place the wheel centres at the loaded radius) --------
# 195/75 R16 C light-truck tyre at ~4.5 bar: 300-350 kN/m is the usual range; the tyre issue's
# .tir should carry the same VERTICAL_STIFFNESS so the truck settles at z̄ ≈ 0.
TYRE_VERTICAL_STIFFNESS = 320.0e3  # N/m per tyre

# --- Unsprung masses (plausible Daily 35C values) ------------------------------------------
# Front wheel (rotating): steel rim 16x5.5 (11 kg) + 195/75 R16 C tyre (12 kg) + brake disc and
# hub flange (7 kg).
MASS_WHEEL_FRONT = 30.0
# Front knuckle (non-rotating unsprung share): knuckle 12, caliper 5, bearing carrier 3, half of
# both wishbones 8, half of tie rod, damper and spring 7.
MASS_KNUCKLE_FRONT = 35.0
# Rear dual wheel, one side: two tyre+rim sets (2 x 23 kg) + drum/disc and hub (10 kg).
MASS_WHEEL_REAR = 56.0
# Rear rigid axle: banjo housing, differential, half shafts, brakes, half of the leaf springs
# and dampers (Daily 35C rear axle assemblies without wheels weigh ~170-210 kg).
MASS_REAR_AXLE = 190.0

MASS_UNSPRUNG_FRONT_CORNER = MASS_WHEEL_FRONT + MASS_KNUCKLE_FRONT
MASS_UNSPRUNG_REAR_AXLE = MASS_REAR_AXLE + 2.0 * MASS_WHEEL_REAR
MASS_UNSPRUNG = 2.0 * MASS_UNSPRUNG_FRONT_CORNER + MASS_UNSPRUNG_REAR_AXLE
MASS_CHASSIS = TEST_MASS - MASS_UNSPRUNG

# Offsets of the unsprung bodies' COMs in their frames.
KNUCKLE_COM_INBOARD = 0.05  # m, knuckle COM inboard of the wheel centre
REAR_AXLE_COM_X = 0.04  # m, differential pinion ahead of the axle centre

# --- Static axle and wheel loads (from the CoG position) -----------------------------------
FRONT_AXLE_LOAD = TEST_MASS * G * (WHEELBASE - FRONT_AXLE_TO_COG) / WHEELBASE  # N
REAR_AXLE_LOAD = TEST_MASS * G * FRONT_AXLE_TO_COG / WHEELBASE  # N
FRONT_WHEEL_LOAD = FRONT_AXLE_LOAD / 2.0  # N, per front tyre
REAR_TYRE_LOAD = REAR_AXLE_LOAD / 4.0  # N, per rear tyre (duals: two per side)

# Loaded radii = wheel centre heights at rest, rounded to 0.1 mm (the design heights).
FRONT_WHEEL_CENTRE_HEIGHT = round(TYRE_RADIUS - FRONT_WHEEL_LOAD / TYRE_VERTICAL_STIFFNESS, 4)
REAR_WHEEL_CENTRE_HEIGHT = round(TYRE_RADIUS - REAR_TYRE_LOAD / TYRE_VERTICAL_STIFFNESS, 4)

# --- Chassis (sprung) COM: whole-vehicle CoG minus the unsprung bodies ---------------------
def _chassis_com():
    sum_mx = TEST_MASS * -FRONT_AXLE_TO_COG
    sum_mz = TEST_MASS * COG_HEIGHT
    # front corners: wheel and knuckle COMs at the wheel centre height, x = 0
    sum_mz -= 2.0 * MASS_UNSPRUNG_FRONT_CORNER * FRONT_WHEEL_CENTRE_HEIGHT
    # rear: axle COM ahead of the axle centre, wheels on the axle line
    sum_mx -= MASS_REAR_AXLE * (-WHEELBASE + REAR_AXLE_COM_X)
    sum_mx -= 2.0 * MASS_WHEEL_REAR * -WHEELBASE
    sum_mz -= MASS_UNSPRUNG_REAR_AXLE * REAR_WHEEL_CENTRE_HEIGHT
    return sum_mx / MASS_CHASSIS, sum_mz / MASS_CHASSIS


CHASSIS_COM_X, CHASSIS_COM_Z = _chassis_com()

# Chassis inertia from radii of gyration of a loaded 3.5 t van (body ~6 m long, ~2 m wide,
# ~2.6 m high): k_x 0.80 m, k_y 1.65 m (~0.28 of the length), k_z 1.70 m.
GYRATION_CHASSIS = (0.80, 1.65, 1.70)

# --- Front suspension --------------------------------------------------------------------
FRONT_MOTION_RATIO = 0.65  # coil-over on the lower wishbone: spring travel / wheel travel
FRONT_WHEEL_RATE = 60.0e3  # N/m at the wheel (spring rate = wheel rate / mr²)
FRONT_SPRING_RATE = FRONT_WHEEL_RATE / FRONT_MOTION_RATIO**2  # N/m at the spring
FRONT_SPRING_PROGRESSION = 0.40  # +40 % rate once the spring is 30 mm into compression
FRONT_SPRING_PROGRESSION_START = 0.030  # m of spring deflection from design
FRONT_SPRING_PROGRESSION_WIDTH = 0.010  # m, softness of the onset (softplus scale)
# Spring force at z̄ = 0: the static tyre load less the unsprung weight as the generalised force
# on z̄ sees it, through the lever. The wheel's COM moves 1:1 with z̄ at zero steer; the
# knuckle's COM sits KNUCKLE_COM_INBOARD inboard, so the camber rotation (ax rate
# FRONT_CAMBER_RATE, checked by truck_front_kinematics.py) lowers its lever to 1 - c · rate.
FRONT_CAMBER_RATE = 0.41061  # rad/m: d ax / d z̄ of the left knuckle at design
KNUCKLE_WEIGHT_LEVER = 1.0 - KNUCKLE_COM_INBOARD * FRONT_CAMBER_RATE
FRONT_UNSPRUNG_GENERALISED_WEIGHT = G * (MASS_WHEEL_FRONT
                                         + MASS_KNUCKLE_FRONT * KNUCKLE_WEIGHT_LEVER)
FRONT_SPRING_PRELOAD = (FRONT_WHEEL_LOAD - FRONT_UNSPRUNG_GENERALISED_WEIGHT) / FRONT_MOTION_RATIO

# Front damper (coil-over, same motion ratio): digressive, rebound/bump ~ 2.3 at speed.
FRONT_DAMPER_LOW = 10.4e3  # N s/m at the damper below the knee (ζ ≈ 0.3 at the wheel)
FRONT_DAMPER_HIGH = 3.1e3  # N s/m at the damper above the knee
FRONT_DAMPER_KNEE = 0.13  # m/s

# Bump stops on the wheel travel (motion ratio 1): free within the gaps.
FRONT_BUMP_GAP = 0.070  # m of jounce before the rubber stop touches
FRONT_REBOUND_GAP = 0.080  # m of rebound before the rebound stop (in the damper) touches
FRONT_BUMP_K1 = 1.5e5  # N/m, initial rate of the stop
FRONT_BUMP_K2 = 6.0e6  # N/m², progression of the stop
BUMP_SOFTNESS = 0.004  # m, softplus scale of the stops' onset

# --- Rear suspension (leaf-sprung rigid axle) ----------------------------------------------
REAR_LEAF_RATE = 60.0e3  # N/m per side at the spring seat (parabolic main leaf)
REAR_HELPER_RATE = 60.0e3  # N/m per side added by the helper leaf
REAR_HELPER_START = 0.040  # m of jounce from design where the helper leaf engages
REAR_HELPER_WIDTH = 0.012  # m, softness of the helper's engagement
REAR_SPRING_TRACK = 1.04  # m between the leaf-spring centres (under the frame rails)
REAR_ANTI_ROLL = 3.0e4  # N m/rad, rear anti-roll bar at the axle
REAR_ROLL_CENTRE_ABOVE_AXLE = 0.14  # m: leaf roll centre at the spring seats (overslung)
REAR_ROLL_STEER = 0.10  # wheel fore-aft shift per unit wheel travel = axle yaw per unit roll
REAR_SWING_RADIUS = 1.0  # m: curvature of the axle's fore-aft path over travel
# Heave preload: the rear axle load less the rear unsprung weight.
REAR_SPRING_PRELOAD = REAR_AXLE_LOAD - MASS_UNSPRUNG_REAR_AXLE * G

REAR_DAMPER_HALF_TRACK = 0.55  # m, lateral position of the dampers on the axle
REAR_DAMPER_INCLINATION = 0.95  # damper travel / vertical travel at the damper
REAR_DAMPER_LOW = 3.4e3  # N s/m per damper below the knee
REAR_DAMPER_HIGH = 1.2e3  # N s/m per damper above the knee
REAR_DAMPER_KNEE = 0.13  # m/s

REAR_BUMP_GAP = 0.070  # m per side
REAR_REBOUND_GAP = 0.090  # m per side
REAR_BUMP_K1 = 1.2e5  # N/m per side
REAR_BUMP_K2 = 5.0e6  # N/m² per side
REAR_BUMP_HALF_TRACK = 0.52  # m, stops above the spring seats

DAMPER_ASYMMETRY = 0.40  # bump × (1 - a), rebound × (1 + a): rebound/bump = 1.4/0.6 ≈ 2.3
DAMPER_ASYMMETRY_SCALE = 0.05  # m/s over which the asymmetry switches (tanh scale)

# --- Steering ----------------------------------------------------------------------------
STEERING_RATIO = 20.0  # steering-wheel angle / mean wheel steer angle, at small angles
ACKERMANN_PERCENT = 0.60  # fraction of the full Ackermann inner/outer difference
KINGPIN_TRACK = 1.663  # m between the kingpin axes at the ground (truck_front_kinematics.py)
STEERING_WHEEL_RANGE = 12.5  # rad either side (~3.98 turns lock to lock)

# Aerodynamic reference: ISO 2533 air at 20 °C and 101.325 kPa.
AIR_DENSITY = 1.204


def chassis_inertia():
    kx, ky, kz = GYRATION_CHASSIS
    m = MASS_CHASSIS
    return (m * kx * kx, m * ky * ky, m * kz * kz)


def report():
    """The static-load and preload arithmetic quoted in models/README.md."""
    lines = []
    p = lines.append
    p(f"test mass                    {TEST_MASS:.1f} kg")
    p(f"unsprung: front corner       {MASS_KNUCKLE_FRONT:.1f} + {MASS_WHEEL_FRONT:.1f} = "
      f"{MASS_UNSPRUNG_FRONT_CORNER:.1f} kg (x2)")
    p(f"unsprung: rear axle          {MASS_REAR_AXLE:.1f} + 2 x {MASS_WHEEL_REAR:.1f} = "
      f"{MASS_UNSPRUNG_REAR_AXLE:.1f} kg")
    p(f"unsprung total               {MASS_UNSPRUNG:.1f} kg")
    p(f"chassis (sprung)             {TEST_MASS:.1f} - {MASS_UNSPRUNG:.1f} = {MASS_CHASSIS:.1f} kg")
    p(f"front axle load              m g (L - a)/L = {TEST_MASS:.0f} x {G} x "
      f"{WHEELBASE - FRONT_AXLE_TO_COG:.3f}/{WHEELBASE} = {FRONT_AXLE_LOAD:.1f} N")
    p(f"rear axle load               m g a/L = {TEST_MASS:.0f} x {G} x "
      f"{FRONT_AXLE_TO_COG}/{WHEELBASE} = {REAR_AXLE_LOAD:.1f} N")
    p(f"front tyre load              {FRONT_WHEEL_LOAD:.1f} N  ({FRONT_WHEEL_LOAD / G:.1f} kg)")
    p(f"rear tyre load (4 tyres)     {REAR_TYRE_LOAD:.1f} N  ({REAR_TYRE_LOAD / G:.1f} kg)")
    kz = TYRE_VERTICAL_STIFFNESS
    p(f"front wheel centre height    {TYRE_RADIUS} - {FRONT_WHEEL_LOAD:.1f}/{kz:.0f}"
      f" = {FRONT_WHEEL_CENTRE_HEIGHT:.5f} m")
    p(f"rear wheel centre height     {TYRE_RADIUS} - {REAR_TYRE_LOAD:.1f}/{kz:.0f}"
      f" = {REAR_WHEEL_CENTRE_HEIGHT:.5f} m")
    p(f"chassis COM                  x = {CHASSIS_COM_X:.5f} m, z = {CHASSIS_COM_Z:.5f} m")
    ixx, iyy, izz = chassis_inertia()
    p(f"chassis inertia              Ixx {ixx:.0f}, Iyy {iyy:.0f}, Izz {izz:.0f} kg m²")
    p(f"front unsprung weight on z̄   ({MASS_WHEEL_FRONT:.0f} + {MASS_KNUCKLE_FRONT:.0f} x "
      f"{KNUCKLE_WEIGHT_LEVER:.5f}) x {G} = {FRONT_UNSPRUNG_GENERALISED_WEIGHT:.1f} N")
    p(f"front spring preload         ({FRONT_WHEEL_LOAD:.1f} - "
      f"{FRONT_UNSPRUNG_GENERALISED_WEIGHT:.1f})"
      f" / {FRONT_MOTION_RATIO} = {FRONT_SPRING_PRELOAD:.1f} N at the spring")
    p(f"front spring rate            {FRONT_WHEEL_RATE:.0f} / {FRONT_MOTION_RATIO}² = "
      f"{FRONT_SPRING_RATE:.0f} N/m at the spring")
    p(f"rear heave spring preload    {REAR_AXLE_LOAD:.1f} - {MASS_UNSPRUNG_REAR_AXLE:.0f} x {G} = "
      f"{REAR_SPRING_PRELOAD:.1f} N (both leaves)")
    p(f"rear leaf roll stiffness     2 k (s/2)² = 2 x {REAR_LEAF_RATE:.0f} x "
      f"({REAR_SPRING_TRACK}/2)² = "
      f"{rear_leaf_roll_stiffness():.0f} N m/rad")
    kf = FRONT_WHEEL_RATE * TRACK_FRONT**2 / 2.0
    kr = rear_leaf_roll_stiffness() + REAR_ANTI_ROLL
    p(f"roll stiffness front/rear    {kf:.0f} / {kr:.0f} N m/rad "
      f"(rear: leaves + bar {REAR_ANTI_ROLL:.0f})")
    return "\n".join(lines)


def rear_leaf_roll_stiffness():
    return 2.0 * REAR_LEAF_RATE * (REAR_SPRING_TRACK / 2.0) ** 2


if __name__ == "__main__":
    print(report())
