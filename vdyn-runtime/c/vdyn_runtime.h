/* vdyn C runtime: what generated C models call (DESIGN §5-6). C99, reentrant (every
 * function works only on its arguments), no malloc, no global mutable state, no VLAs; clean
 * under `cc -std=c99 -Wall -Wextra -Werror -pedantic -O2`. Link with -lm.
 *
 * Every function is the twin of a Rust one in vdyn-runtime (named below) with the same
 * operation order, so C and Rust agree to round-off (tests/c_runtime.rs measures it).
 * Units SI, angles in radians, axes ISO 8855 (road, global) and ISO-W (tyre).
 * How a generated file initialises these structs: c/README.md. */

#ifndef VDYN_RUNTIME_H
#define VDYN_RUNTIME_H

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Tables (vdyn_runtime::table) -------------------------------------------------------- */

/* Value and derivatives of one output at a point: d[i] = ∂/∂x_i, dd[i][j] = ∂²/∂x_i∂x_j
 * (symmetric); entries of variables the table does not have are zero. */
typedef struct {
    double value;
    double d[2];
    double dd[2][2];
} vdyn_table_value;

/* A spline table of `nvars` (1 or 2) variables and `noutputs` outputs on a regular grid: axis
 * i has the values start[i] + k step[i], k = 0 .. len[i] - 1 (len >= 2, step > 0).
 * `coefficients` in the layout of Rust `Table::coefficients()`: [cell][output][coefficient],
 * cells row-major (last axis fastest), 4 power-basis coefficients u^p per cell and output in
 * 1-D, 16 (u1^p u2^q at index 4p + q) in 2-D; u in [0, 1] the local coordinate of the cell. */
/* `extrapolate`: what the table does outside its range (Rust `table::Extrapolation`; 0, the
 * default of a designated initializer, is linear). */
#define VDYN_TABLE_LINEAR 0
#define VDYN_TABLE_CLAMP 1
#define VDYN_TABLE_ERROR 2
typedef struct {
    int nvars, noutputs;
    double start[2], step[2];
    int len[2];
    const double *coefficients;
    int extrapolate;
} vdyn_table;

/* Every output at x (nvars values) into out[0 .. noutputs-1] (Rust `Table::eval`). Returns 1
 * when a coordinate was outside its range (beyond an end by more than 1e-9 of a step), else 0;
 * the caller counts these range exits. Outside, the table extrapolates linearly from the edge
 * value and slope (zero second derivative), or with VDYN_TABLE_CLAMP holds the value at the end
 * with zero derivatives with respect to the clamped variable. A NaN coordinate gives NaN
 * values. */
int vdyn_table_eval(const vdyn_table *t, const double *x, vdyn_table_value *out);

/* Bit `p` of a part mask selects part p of an output: 0 the value, 1 + i d[i], 3 + 2i + j
 * dd[i][j] (the numbering of the plan's table outputs). */
#define VDYN_TABLE_ALL_PARTS 0x7f

/* Only the parts of each output that parts[k] selects, into out[k] for k = 0 .. noutputs-1
 * (Rust `Table::eval_parts`): every number computed has the bits vdyn_table_eval gives it;
 * the others are not written. Returns 1 when outside, as vdyn_table_eval. */
int vdyn_table_eval_parts(const vdyn_table *t, const double *x, const unsigned char *parts,
                          vdyn_table_value *out);

/* ---- Magic Formula tyre (vdyn_runtime::tyre) --------------------------------------------- */

/* Every numeric parameter of a Magic Formula tyre, SI (the .tir's [UNITS] already applied):
 * member names are the lower-case .tir keys, in the order of Rust `TyreParams`' groups.
 * `fittyp` is FITTYP (6 or 21: MF 5.2; 61: MF 6.1; 62: MF 6.2), `mu_road` the road friction
 * multiplier on LMUX and LMUY (Rust `MagicFormula::mu_road`, 1 by default). Nothing in it is
 * derived: any member can be changed at run time (an FMU's tunable scaling factor) and the
 * next call uses it. vdyn-gen writes the initialiser from Rust `MagicFormula::c_fields()`,
 * which lists exactly these members in this order. */
typedef struct {
    double fittyp, mu_road;
    /* Model: [MODEL] and the numeric keys of [MDI_HEADER] (FITTYP is [TyreParams::version]). */
    double longvl, vxlow, road_increment, road_direction, user_sub_id, n_tire_states, use_mode,
        hmax_local, time_switch_integ, switch_integ, file_version;
    /* Dimensions: [DIMENSION] */
    double unloaded_radius, width, aspect_ratio, rim_radius, rim_width;
    /* OperatingConditions: [OPERATING_CONDITIONS] */
    double inflpres, nompres;
    /* Inertia: [INERTIA] (MASS of this section; the [UNITS] MASS is a unit name) */
    double mass, ixx, iyy, belt_mass, belt_ixx, belt_iyy, gravity;
    /* Vertical: [VERTICAL] */
    double fnomin, vertical_stiffness, vertical_damping, mc_contour_a, mc_contour_b, breff,
        dreff, freff, q_re0, q_v1, q_v2, q_fz2, q_fz3, q_fcx, q_fcy, q_cam, pfz1, bottom_offst,
        bottom_stiff, q_fcy2, q_cam1, q_cam2, q_cam3, q_fys1, q_fys2, q_fys3;
    /* Structural: [STRUCTURAL] */
    double longitudinal_stiffness, lateral_stiffness, yaw_stiffness, freq_long, freq_lat,
        freq_yaw, freq_windup, damp_long, damp_lat, damp_yaw, damp_windup, damp_residual,
        damp_vlow, q_bvx, q_bvt, pcfx1, pcfx2, pcfx3, pcfy1, pcfy2, pcfy3, pcmz1;
    /* ContactPatch: [CONTACT_PATCH] (Q_A1/Q_A2: MF 5.2 contact length) */
    double q_ra1, q_ra2, q_rb1, q_rb2, ellips_shift, ellips_length, ellips_height, ellips_order,
        ellips_max_step, ellips_nwidth, ellips_nlength, env_c1, env_c2, q_a1, q_a2;
    /* Ranges: The validity ranges: [INFLATION_PRESSURE_RANGE], [VERTICAL_FORCE_RANGE], [LONG_SLIP_RANGE], [SLIP_ANGLE_RANGE], [INCLINATION_ANGLE_RANGE]. */
    double presmin, presmax, fzmin, fzmax, kpumin, kpumax, alpmin, alpmax, cammin, cammax;
    /* Scaling: [SCALING_COEFFICIENTS] (all default 1). Road friction enters through MagicFormula::mu_road, which multiplies LMUX and LMUY. */
    double lfzo, lcx, lmux, lex, lkx, lhx, lvx, lcy, lmuy, ley, lky, lhy, lvy, ltr, lres, lxal,
        lyka, lvyka, ls, lkyc, lkzc, lvmx, lmx, lmy, lmp, lgax, lgay, lgaz, lgyr, lsgkp, lsgal;
    /* Longitudinal: [LONGITUDINAL_COEFFICIENTS] (PTX1-3: MF 5.2 relaxation length) */
    double pcx1, pdx1, pdx2, pdx3, pex1, pex2, pex3, pex4, pkx1, pkx2, pkx3, phx1, phx2, pvx1,
        pvx2, ppx1, ppx2, ppx3, ppx4, rbx1, rbx2, rbx3, rcx1, rex1, rex2, rhx1, ptx1, ptx2,
        ptx3;
    /* Overturning: [OVERTURNING_COEFFICIENTS] */
    double qsx1, qsx2, qsx3, qsx4, qsx5, qsx6, qsx7, qsx8, qsx9, qsx10, qsx11, qsx12, qsx13,
        qsx14, ppmx1;
    /* Lateral: [LATERAL_COEFFICIENTS] (PHY3, PTY1-2: MF 5.2) */
    double pcy1, pdy1, pdy2, pdy3, pey1, pey2, pey3, pey4, pey5, pky1, pky2, pky3, pky4, pky5,
        pky6, pky7, phy1, phy2, phy3, pvy1, pvy2, pvy3, pvy4, ppy1, ppy2, ppy3, ppy4, ppy5,
        rby1, rby2, rby3, rby4, rcy1, rey1, rey2, rhy1, rhy2, rvy1, rvy2, rvy3, rvy4, rvy5,
        rvy6, pty1, pty2;
    /* Rolling: [ROLLING_COEFFICIENTS] */
    double qsy1, qsy2, qsy3, qsy4, qsy5, qsy6, qsy7, qsy8;
    /* Aligning: [ALIGNING_COEFFICIENTS] */
    double qbz1, qbz2, qbz3, qbz4, qbz5, qbz9, qbz10, qcz1, qdz1, qdz2, qdz3, qdz4, qdz6, qdz7,
        qdz8, qdz9, qdz10, qdz11, qez1, qez2, qez3, qez4, qez5, qhz1, qhz2, qhz3, qhz4, ppz1,
        ppz2, ssz1, ssz2, ssz3, ssz4, qtz1, mbelt;
    /* TurnSlip: [TURNSLIP_COEFFICIENTS] (defaults: MF-Tyre / MFeval) */
    double pdxp1, pdxp2, pdxp3, pkyp1, pdyp1, pdyp2, pdyp3, pdyp4, phyp1, phyp2, phyp3, phyp4,
        pecp1, pecp2, qdtp1, qcrp1, qcrp2, qbrp1, qdrp1;
} vdyn_mf;

/* The 3-digit use mode (Rust `UseMode`): hundreds 1|2 = input limit checks on|off, tens 1|2 =
 * alpha* = alpha, gamma* = gamma | alpha* = tan(alpha) sgn(Vx), gamma* = sin(gamma), units
 * 1|2 = combined slip without|with turn slip. */
typedef struct {
    int limit_checks, alpha_star, turn_slip;
} vdyn_use_mode;

/* Decodes a use-mode code; returns 0, or -1 (and `mode` untouched) for an invalid code. */
int vdyn_use_mode_from_code(int code, vdyn_use_mode *mode);

/* One operating point, ISO-W, SI (Rust `TyreInput`). p <= 0 means INFLPRES; omega_given = 0:
 * the wheel speed is found from Vx and kappa (omega = (1 + kappa) Vx / Re, iterated). */
typedef struct {
    double fz, kappa, alpha, gamma, phit, vx, p;
    int omega_given;
    double omega;
} vdyn_tyre_input;

/* All outputs of one steady-state evaluation (Rust `TyreOutput`, same members and order). */
typedef struct {
    double fx, fy, mz, mx, my;
    double t, mzr, mux, muy, kxk, kya, sigma_kappa, sigma_alpha, cx, cy;
    double re, omega, rho, rl, contact_length_2a, contact_width_2b, cz;
    double dfx_dkappa, dfy_dalpha;
} vdyn_tyre_output;

/* Steady-state forces, moments and extras (Rust `MagicFormula::steady_state`). */
void vdyn_mf_steady_state(const vdyn_mf *mf, vdyn_use_mode mode, const vdyn_tyre_input *input,
                          vdyn_tyre_output *out);

/* vdyn_mf_steady_state on a road whose friction is road_mu times that of the surface the
 * file was fitted on: LMUX*, LMUY* get mu_road * road_mu (4.E7); road_mu = 1 is
 * vdyn_mf_steady_state. Its forces are those of vdyn_mf_forces_on_road. */
void vdyn_mf_steady_state_on_road(const vdyn_mf *mf, vdyn_use_mode mode,
                                  const vdyn_tyre_input *input, double road_mu,
                                  vdyn_tyre_output *out);

/* The forces, moments and slip slopes of one evaluation alone (Rust `TyreForces`: the members
 * of vdyn_tyre_output of the same names, with the same values). */
typedef struct {
    double fx, fy, mz, mx, my;
    double t, mzr, mux, muy, kxk, kya, omega;
    double dfx_dkappa, dfy_dalpha;
} vdyn_tyre_forces;

/* What a vehicle model needs at every evaluation (Rust `MagicFormula::forces`): the numbers
 * of vdyn_mf_steady_state without the radii, contact patch, carcass stiffnesses and
 * relaxation lengths. */
void vdyn_mf_forces(const vdyn_mf *mf, vdyn_use_mode mode, const vdyn_tyre_input *input,
                    vdyn_tyre_forces *out);

/* vdyn_mf_forces on a road of friction road_mu (Rust `MagicFormula::forces_on_road`):
 * LMUX*, LMUY* get mu_road * road_mu (4.E7); road_mu = 1 is vdyn_mf_forces. */
void vdyn_mf_forces_on_road(const vdyn_mf *mf, vdyn_use_mode mode, const vdyn_tyre_input *input,
                            double road_mu, vdyn_tyre_forces *out);

/* Normal load from the deflection, with dFz/drho and dFz/drho_dot (Rust
 * `MagicFormula::vertical_force`); pressure <= 0 means INFLPRES. */
typedef struct {
    double fz, dfz_drho, dfz_drho_dot;
} vdyn_vertical_force;

vdyn_vertical_force vdyn_mf_vertical_force(const vdyn_mf *mf, double rho, double rho_dot,
                                           double omega, double gamma, double fx, double fy,
                                           double pressure);

/* ---- Road and contact (vdyn_runtime::road, contact) -------------------------------------- */

/* The flat road (Rust `RoadConfig::Flat` without friction regions): the plane
 * z = height0 + x tan(slope) + y tan(bank), friction mu. */
typedef struct {
    double height0, slope, bank, mu;
} vdyn_flat_road;

/* The road under a point (Rust `SurfacePoint`). */
typedef struct {
    double height;
    double normal[3];
    double gradient[2];
    double mu;
} vdyn_surface_point;

/* Height, unit up normal, gradient and friction of the flat road at (x, y); returns 1, or 0
 * (off the road) when x or y is not finite. */
int vdyn_flat_road_surface(const vdyn_flat_road *road, double x, double y,
                           vdyn_surface_point *out);

/* A friction region (Rust `FrictionRegion`): the rectangle [x_min, x_max] × [y_min, y_max],
 * edges included, with its own mu. */
typedef struct {
    double x_min, x_max, y_min, y_max, mu;
} vdyn_friction_region;

/* A triangular-mesh road (Rust `MeshRoad`, filled from `MeshRoad::c_data()`; every array
 * embedded as static const data). Triangle t: vertices[9t .. 9t+8] (3 vertices × xyz),
 * normals[3t .. 3t+2] (unit, up-facing), mu[t] (its material's mu), bounds[6t .. 6t+5]
 * (x_min, x_max, y_min, y_max, z_min, z_max), vertical[t] (1: a vertical face, never a
 * height). The x-y query grid: nx × ny square cells of edge `cell` from (x0, y0); cell
 * c = j nx + i lists the triangles cell_items[cell_start[c] .. cell_start[c+1] - 1]
 * (unsigned int: 32 bits). Friction regions are painted in order over the face's mu. */
typedef struct {
    int ntriangles;
    const double *vertices;
    const double *normals;
    const double *mu;
    const double *bounds;
    const unsigned char *vertical;
    double x0, y0, cell;
    int nx, ny;
    const unsigned int *cell_start;
    const unsigned int *cell_items;
    int nregions;
    const vdyn_friction_region *regions;
} vdyn_mesh_road;

/* The highest face on the vertical ray at (x, y) (Rust `MeshRoad::surface`); returns 1, or 0
 * off the mesh. */
int vdyn_mesh_road_surface(const vdyn_mesh_road *road, double x, double y,
                           vdyn_surface_point *out);

/* The face nearest below z on the vertical ray at (x, y), else the nearest above (bridges,
 * tunnels; Rust `MeshRoad::surface_near`); returns 1, or 0 off the mesh. */
int vdyn_mesh_road_surface_near(const vdyn_mesh_road *road, double x, double y, double z,
                                vdyn_surface_point *out);

/* An effective road plane under a tyre: a point, the unit up normal, friction (Rust
 * `RoadPlane`). */
typedef struct {
    double point[3];
    double normal[3];
    double mu;
} vdyn_road_plane;

/* The ISO-W contact frame of one tyre (Rust `ContactFrame`). */
typedef struct {
    double point[3], x[3], y[3], normal[3];
    double gamma, sin_gamma, loaded_radius, penetration, mu;
} vdyn_contact_frame;

/* Contact frame of a tyre of unloaded radius r0, centre `centre`, unit spin axis `axis` on
 * `plane` (Rust `contact::contact_frame`); returns 1, or 0 when the wheel lies flat on the
 * plane or its centre is not above it. */
int vdyn_contact_frame_on_plane(const double centre[3], const double axis[3], double r0,
                                const vdyn_road_plane *plane, vdyn_contact_frame *out);

/* Single-point contact plane on the flat road (Rust `contact::single_point_plane`); returns 1,
 * or 0 off the road. */
int vdyn_flat_single_point_plane(const vdyn_flat_road *road, const double centre[3],
                                 const double axis[3], vdyn_road_plane *out);

/* Single-point contact plane on a mesh road (the road under the wheel centre, nearest below
 * the centre's height, then under the contact point found with that plane); returns 1, or 0
 * off the road. */
int vdyn_mesh_single_point_plane(const vdyn_mesh_road *road, const double centre[3],
                                 const double axis[3], vdyn_road_plane *out);

/* ---- The tyre force element (vdyn_runtime::tyre_force::tyre_call) ----------------------- */

#define VDYN_TYRE_CALL_ARGUMENTS 19
#define VDYN_TYRE_CALL_OUTPUTS 22

/* `contact` of vdyn_tyre_setup (Rust `ContactMethod`). The C runtime implements the single
 * point contact; a setup with VDYN_CONTACT_ENVELOPING gives NaN outputs. */
#define VDYN_CONTACT_SINGLE_POINT 0
#define VDYN_CONTACT_ENVELOPING 1

/* A tyre element's fixed set-up (Rust `TyreSetup`): mirror = 1 evaluates the mirror image of
 * the property file's tyre (element side differs from TYRESIDE), use_mode the 3-digit code
 * (vdyn-gen writes the element's, 211 by default), offset of the tyre centre from the wheel
 * frame origin (wheel frame), spin_axis the spin joint's axis (rotated by the wheel rotation
 * to the global spin axis). */
typedef struct {
    int mirror;
    int use_mode;
    int contact;
    double offset[3];
    double spin_axis[3];
} vdyn_tyre_setup;

/* One tyre element from its wheel's motion, exactly Rust `tyre_force::tyre_call` (steady-state
 * slips). wheel: rotation (row-major, 9), position (3), velocity of the body point at the
 * global origin ṡ (3), angular velocity ω (3), spin rate, all global. out: force (3), moment
 * (3) applied at the contact point on the wheel, contact point (3), normal (3), x axis (3),
 * y axis (3), k_z, c_z, c_x, c_y; all zero without contact (off the road or no penetration);
 * all NaN for an invalid use mode or an unsupported contact method. */
void vdyn_tyre_call(const vdyn_mf *mf, const vdyn_tyre_setup *setup, const vdyn_flat_road *road,
                    const double wheel[VDYN_TYRE_CALL_ARGUMENTS],
                    double out[VDYN_TYRE_CALL_OUTPUTS]);

/* vdyn_tyre_call on a mesh road (Rust `tyre_call` with a `MeshRoad`). */
void vdyn_tyre_call_mesh(const vdyn_mf *mf, const vdyn_tyre_setup *setup,
                         const vdyn_mesh_road *road, const double wheel[VDYN_TYRE_CALL_ARGUMENTS],
                         double out[VDYN_TYRE_CALL_OUTPUTS]);

/* ---- Vehicle events (vdyn_events.c; Rust `events.rs` `EventDetector::update`) ---- */

/* Flag bits of vdyn_events_update (Rust `events::EVENT_*`). */
#define VDYN_EVENT_WHEEL_LIFT 1u          /* some tyre lifted (Fz = 0 longer than the lift time) */
#define VDYN_EVENT_ROLLOVER 2u            /* |roll| > rollover_angle, or one side's tyres all lifted */
#define VDYN_EVENT_SPIN_OUT 4u            /* |sideslip| > spin_out_angle at speed */
#define VDYN_EVENT_OFF_ROAD 8u            /* some tyre's contact found no road */
#define VDYN_EVENT_CARDAN_SINGULARITY 16u /* |chassis beta| > cardan_limit: stop */
/* At most this many tyres (the bits of the per-tyre masks). */
#define VDYN_EVENTS_MAX_TYRES 32

/* The thresholds (radians, seconds, m/s; Rust `EventLimits`). Defaults: 45 deg, 30 deg, 2 m/s,
 * 0.05 s, 85 deg. */
typedef struct {
    double rollover_angle;
    double spin_out_angle;
    double spin_out_min_speed;
    double wheel_lift_time;
    double cardan_limit;
} vdyn_event_limits;

/* The detector's state (zero it, or call vdyn_events_init, before the first update): per tyre
 * the time its Fz became 0 (unloaded bit set while it stays 0), the tyres lifted and off the
 * road (bit k: tyre k), the flags of the last update. */
typedef struct {
    double unloaded_since[VDYN_EVENTS_MAX_TYRES];
    unsigned long unloaded;
    unsigned long lifted;
    unsigned long off_road;
    unsigned flags;
} vdyn_events;

void vdyn_events_init(vdyn_events *e);
void vdyn_event_limits_default(vdyn_event_limits *l);

/* One accepted state at time t: roll and sideslip (rad) and ground speed (m/s) of the CoG
 * point, beta the chassis' middle Cardan angle (state q of the free joint's 5th coordinate),
 * fz[k] the normal load of tyre k (N; the outputs' <tyre>_FZ), left[k] 1 for a left tyre,
 * off_road[k] nonzero when its contact found no road (NULL: all on the road). Returns the
 * flags that hold now (VDYN_EVENT_*); e->lifted, e->off_road say which tyres. */
unsigned vdyn_events_update(vdyn_events *e, const vdyn_event_limits *l, int ntyres,
                            const int *left, double t, double roll, double sideslip, double speed,
                            double beta, const double *fz, const unsigned char *off_road);

#ifdef __cplusplus
}
#endif

#endif /* VDYN_RUNTIME_H */
