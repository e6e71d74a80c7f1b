/* Tyre–road contact geometry (vdyn-runtime/src/contact.rs; seed §II-C): the ISO-W contact
 * frame, contact point, loaded radius and penetration from the wheel centre, the spin axis and
 * a road plane; the single-point contact plane on the flat and the mesh road. */

#include "vdyn_runtime.h"

#include <math.h>

static double vdyn_dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void vdyn_cross3(const double a[3], const double b[3], double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

int vdyn_contact_frame_on_plane(const double centre[3], const double axis[3], double r0,
                                const vdyn_road_plane *plane, vdyn_contact_frame *out)
{
    const double *n = plane->normal;
    double heading[3], d[3], relative[3], cos_gamma, height, loaded_radius, sin_gamma;
    int i;
    vdyn_cross3(axis, n, heading);
    cos_gamma = sqrt(vdyn_dot3(heading, heading)); /* |a × n| = cos γ */
    if (!(cos_gamma > 1e-6)) {
        return 0;
    }
    for (i = 0; i < 3; ++i) {
        out->x[i] = heading[i] / cos_gamma;
    }
    vdyn_cross3(n, out->x, out->y);
    /* In-plane direction from the centre towards the road: d = a × x_W. */
    vdyn_cross3(axis, out->x, d);
    for (i = 0; i < 3; ++i) {
        relative[i] = centre[i] - plane->point[i];
    }
    height = vdyn_dot3(n, relative); /* centre above the plane, along n */
    if (!(height > 0.0)) {
        return 0;
    }
    /* centre + R_l d lies on the plane: n·(c − p0) + R_l n·d = 0, n·d = −cos γ. */
    loaded_radius = height / cos_gamma;
    for (i = 0; i < 3; ++i) {
        out->point[i] = centre[i] + d[i] * loaded_radius;
        out->normal[i] = n[i];
    }
    sin_gamma = vdyn_dot3(axis, n);
    if (sin_gamma < -1.0) {
        sin_gamma = -1.0;
    }
    if (sin_gamma > 1.0) {
        sin_gamma = 1.0;
    }
    out->gamma = asin(sin_gamma);
    out->loaded_radius = loaded_radius;
    out->penetration = r0 - loaded_radius;
    out->mu = plane->mu;
    return 1;
}

/* A road's surface under (x, y), the layer nearest below z where it has several */
typedef int (*vdyn_surface_query)(const void *road, double x, double y, double z,
                                  vdyn_surface_point *out);

/* The road plane under (x, y), as `single_point_plane`'s query */
static int vdyn_plane_at(vdyn_surface_query query, const void *road, double x, double y,
                         double z, vdyn_road_plane *out)
{
    vdyn_surface_point s;
    int i;
    if (!query(road, x, y, z, &s)) {
        return 0;
    }
    out->point[0] = x;
    out->point[1] = y;
    out->point[2] = s.height;
    for (i = 0; i < 3; ++i) {
        out->normal[i] = s.normal[i];
    }
    out->mu = s.mu;
    return 1;
}

/* `contact::single_point_plane`: the road is queried under the wheel centre, then once more
 * under the contact point found with that plane (on a plane both give the same plane up to
 * round-off; on a curved road the second is the better estimate). */
static int vdyn_single_point_plane(vdyn_surface_query query, const void *road,
                                   const double centre[3], const double axis[3], double r0,
                                   vdyn_road_plane *out)
{
    vdyn_road_plane first, second;
    vdyn_contact_frame frame;
    if (!vdyn_plane_at(query, road, centre[0], centre[1], centre[2], &first)) {
        return 0;
    }
    if (vdyn_contact_frame_on_plane(centre, axis, r0, &first, &frame) &&
        vdyn_plane_at(query, road, frame.point[0], frame.point[1], centre[2], &second)) {
        *out = second;
    } else {
        *out = first;
    }
    return 1;
}

static int vdyn_flat_query(const void *road, double x, double y, double z,
                           vdyn_surface_point *out)
{
    (void)z; /* one layer */
    return vdyn_flat_road_surface((const vdyn_flat_road *)road, x, y, out);
}

static int vdyn_mesh_query(const void *road, double x, double y, double z,
                           vdyn_surface_point *out)
{
    return vdyn_mesh_road_surface_near((const vdyn_mesh_road *)road, x, y, z, out);
}

int vdyn_flat_single_point_plane(const vdyn_flat_road *road, const double centre[3],
                                 const double axis[3], double r0, vdyn_road_plane *out)
{
    return vdyn_single_point_plane(vdyn_flat_query, road, centre, axis, r0, out);
}

int vdyn_mesh_single_point_plane(const vdyn_mesh_road *road, const double centre[3],
                                 const double axis[3], double r0, vdyn_road_plane *out)
{
    return vdyn_single_point_plane(vdyn_mesh_query, road, centre, axis, r0, out);
}
