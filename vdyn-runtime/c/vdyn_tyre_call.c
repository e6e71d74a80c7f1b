/* The tyre force element for generated code (vdyn-runtime/src/tyre_force.rs: `tyre_call`,
 * `evaluate_tyre`, `tyre_forces` without relaxation): contact frame and point on the road,
 * steady-state slips from the wheel's motion, Magic Formula forces and moments applied at the
 * contact point on the wheel, and the tangent coefficients k_z, c_z, c_x, c_y.
 *
 * Slips (ISO-W): κ = −V_sx / V̂, tan α = V_sy / V̂ with V_s the velocity of the wheel's material
 * point at the contact point and V̂ = smooth_speed(V_x) (|V_x| above 2 v_low, v_low +
 * V_x²/(4 v_low) below, v_low = max(VXLOW, 1e-3)); the rolling resistance moment is faded by
 * V_x / V̂. Normal load from the penetration, ρ̇ = −n·v_P. */

#include "vdyn_mf_internal.h"

static double vdyn_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* velocity + ω × r (`BodyState::velocity_at`) */
static void vdyn_velocity_at(const double velocity[3], const double w[3], const double r[3],
                             double out[3])
{
    out[0] = velocity[0] + (w[1] * r[2] - w[2] * r[1]);
    out[1] = velocity[1] + (w[2] * r[0] - w[0] * r[2]);
    out[2] = velocity[2] + (w[0] * r[1] - w[1] * r[0]);
}

/* R v with R row-major */
static void vdyn_rotate(const double r[9], const double v[3], double out[3])
{
    int i;
    for (i = 0; i < 3; ++i) {
        out[i] = r[3 * i] * v[0] + r[3 * i + 1] * v[1] + r[3 * i + 2] * v[2];
    }
}

/* `|v|` made smooth and positive (tyre_force.rs `smooth_speed`) */
static double vdyn_smooth_speed(double v, double v_low)
{
    if (fabs(v) >= 2.0 * v_low) {
        return fabs(v);
    }
    return v_low + v * v / (4.0 * v_low);
}

/* The contact plane under a wheel on one kind of road */
typedef int (*vdyn_plane_query)(const void *road, const double centre[3], const double axis[3],
                                double r0, vdyn_road_plane *out);

static int vdyn_flat_plane(const void *road, const double centre[3], const double axis[3],
                           double r0, vdyn_road_plane *out)
{
    return vdyn_flat_single_point_plane((const vdyn_flat_road *)road, centre, axis, r0, out);
}

static int vdyn_mesh_plane(const void *road, const double centre[3], const double axis[3],
                           double r0, vdyn_road_plane *out)
{
    return vdyn_mesh_single_point_plane((const vdyn_mesh_road *)road, centre, axis, r0, out);
}

/* `evaluate_tyre` + `tyre_forces` (no relaxation) + `tyre_call`'s packing */
static void vdyn_tyre_element(const vdyn_mf *mf, const vdyn_tyre_setup *setup,
                              vdyn_plane_query plane_under, const void *road,
                              const double wheel[VDYN_TYRE_CALL_ARGUMENTS],
                              double out[VDYN_TYRE_CALL_OUTPUTS])
{
    const double *rotation = wheel, *position = wheel + 9, *velocity = wheel + 12;
    const double *angular_velocity = wheel + 15;
    double spin_rate = wheel[18];
    double axis[3], centre[3], offset[3], centre_velocity[3], contact_velocity[3];
    double v_low, vx, vsx, vsy, speed, kappa, alpha, gamma, yaw_rate, phit, rho_dot, mirror;
    double my, cos_alpha, damping;
    vdyn_use_mode mode;
    vdyn_road_plane plane;
    vdyn_contact_frame frame;
    vdyn_vertical_force vertical;
    vdyn_tyre_input input;
    vdyn_tyre_output ss;
    int i;
    for (i = 0; i < VDYN_TYRE_CALL_OUTPUTS; ++i) {
        out[i] = 0.0;
    }
    if (vdyn_use_mode_from_code(setup->use_mode, &mode) != 0 ||
        setup->contact != VDYN_CONTACT_SINGLE_POINT) {
        for (i = 0; i < VDYN_TYRE_CALL_OUTPUTS; ++i) {
            out[i] = NAN;
        }
        return;
    }
    vdyn_rotate(rotation, setup->spin_axis, axis);
    vdyn_rotate(rotation, setup->offset, offset);
    for (i = 0; i < 3; ++i) {
        centre[i] = position[i] + offset[i];
    }
    if (!plane_under(road, centre, axis, mf->unloaded_radius, &plane) ||
        !vdyn_contact_frame_on_plane(centre, axis, mf->unloaded_radius, &plane, &frame) ||
        !(frame.penetration > 0.0)) {
        return; /* no contact: all zero */
    }
    vdyn_velocity_at(velocity, angular_velocity, centre, centre_velocity);
    vdyn_velocity_at(velocity, angular_velocity, frame.point, contact_velocity);

    /* tyre_forces */
    v_low = fmax(mf->vxlow, 1e-3);
    vx = vdyn_dot(centre_velocity, frame.x);
    vsx = vdyn_dot(contact_velocity, frame.x);
    vsy = vdyn_dot(contact_velocity, frame.y);
    speed = vdyn_smooth_speed(vx, v_low);
    kappa = -vsx / speed;
    alpha = atan(vsy / speed);
    gamma = frame.gamma;
    /* Turn slip φ_t = −(ψ̇ − Ω sin γ)/V̂ with ψ̇ the carrier's yaw rate about the normal. */
    yaw_rate = vdyn_dot(angular_velocity, frame.normal) - spin_rate * vdyn_dot(axis, frame.normal);
    phit = -(yaw_rate - spin_rate * sin(gamma)) / speed;
    rho_dot = -vdyn_dot(contact_velocity, frame.normal);
    vertical = vdyn_mf_vertical_force(mf, frame.penetration, rho_dot, spin_rate, gamma, 0.0, 0.0,
                                      0.0);
    mirror = setup->mirror ? -1.0 : 1.0;
    input.fz = vertical.fz;
    input.kappa = kappa;
    input.alpha = mirror * alpha;
    input.gamma = mirror * gamma;
    input.phit = mirror * phit;
    input.vx = speed;
    input.p = 0.0;
    input.omega_given = 1;
    input.omega = spin_rate;
    damping = 1.0 / speed;
    vdyn_mf_steady_state(mf, mode, &input, &ss);
    ss.fy = mirror * ss.fy;
    ss.mx = mirror * ss.mx;
    /* evaluated at V̂ > 0: fade and sign by V_x / V̂ */
    my = ss.my * vx / speed;
    ss.mz = mirror * ss.mz;
    for (i = 0; i < 3; ++i) {
        out[i] = frame.x[i] * ss.fx + frame.y[i] * ss.fy + frame.normal[i] * vertical.fz;
        out[3 + i] = frame.x[i] * ss.mx + frame.y[i] * my + frame.normal[i] * ss.mz;
        out[6 + i] = frame.point[i];
        out[9 + i] = frame.normal[i];
        out[12 + i] = frame.x[i];
        out[15 + i] = frame.y[i];
    }
    cos_alpha = cos(alpha);
    out[18] = vertical.dfz_drho;
    out[19] = vertical.dfz_drho_dot;
    out[20] = ss.dfx_dkappa * damping;
    /* dFy/dα of the mirrored tyre equals the file's at (−α, −γ) */
    out[21] = -ss.dfy_dalpha * cos_alpha * cos_alpha * damping;
}

void vdyn_tyre_call(const vdyn_mf *mf, const vdyn_tyre_setup *setup, const vdyn_flat_road *road,
                    const double wheel[VDYN_TYRE_CALL_ARGUMENTS],
                    double out[VDYN_TYRE_CALL_OUTPUTS])
{
    vdyn_tyre_element(mf, setup, vdyn_flat_plane, road, wheel, out);
}

void vdyn_tyre_call_mesh(const vdyn_mf *mf, const vdyn_tyre_setup *setup,
                         const vdyn_mesh_road *road, const double wheel[VDYN_TYRE_CALL_ARGUMENTS],
                         double out[VDYN_TYRE_CALL_OUTPUTS])
{
    vdyn_tyre_element(mf, setup, vdyn_mesh_plane, road, wheel, out);
}
