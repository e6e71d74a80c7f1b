/* Triangular-mesh road point queries (vdyn-runtime/src/road/mesh.rs, triangle.rs): the x-y
 * query grid gives the candidate faces of a point; a face answers when (x, y) lies in its x-y
 * projection (edges included within a relative 1e-12) and it is not vertical; its height is
 * that of its plane, its normal its own (up-facing), its friction the regions' over its
 * material's. */

#include "vdyn_runtime.h"

#include <math.h>

/* `CellGrid::column` / `row`: the cell index of a coordinate, clamped to [0, n - 1] */
static int vdyn_mesh_cell_index(double origin, double cell, int n, double x)
{
    double c = floor((x - origin) / cell);
    if (c <= 0.0 || isnan(c)) {
        return 0;
    }
    return c < (double)(n - 1) ? (int)c : n - 1;
}

static int vdyn_mesh_contains(const vdyn_mesh_road *r, double x, double y)
{
    return x >= r->x0 && y >= r->y0 && x <= r->x0 + (double)r->nx * r->cell &&
           y <= r->y0 + (double)r->ny * r->cell;
}

/* Point-in-triangle in the x-y projection by the signs of the three edge functions
 * (triangle.rs `contains_xy`) */
static int vdyn_triangle_contains_xy(const double *v, double x, double y)
{
    const double *a = v, *b = v + 3, *c = v + 6;
    double d0 = (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
    double d1 = (c[0] - b[0]) * (y - b[1]) - (c[1] - b[1]) * (x - b[0]);
    double d2 = (a[0] - c[0]) * (y - c[1]) - (a[1] - c[1]) * (x - c[0]);
    double area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    double tol = 1.0e-12 * fabs(area2);
    if (area2 > 0.0) {
        return d0 >= -tol && d1 >= -tol && d2 >= -tol;
    }
    if (area2 < 0.0) {
        return d0 <= tol && d1 <= tol && d2 <= tol;
    }
    return 0;
}

/* Height of the plane through p with normal n above (x, y); 0 for a vertical plane
 * (triangle.rs `plane_height`) */
static int vdyn_plane_height(const double *p, const double *n, double x, double y, double *z)
{
    if (fabs(n[2]) < 1.0e-12) {
        return 0;
    }
    *z = p[2] - (n[0] * (x - p[0]) + n[1] * (y - p[1])) / n[2];
    return 1;
}

/* friction.rs `mu_over`: the last region containing the point, else `base` */
static double vdyn_mesh_mu_over(const vdyn_mesh_road *r, double base, double x, double y)
{
    int k;
    for (k = r->nregions - 1; k >= 0; --k) {
        const vdyn_friction_region *g = r->regions + k;
        if (x >= g->x_min && x <= g->x_max && y >= g->y_min && y <= g->y_max) {
            return g->mu;
        }
    }
    return base;
}

/* `MeshRoad::surface_of` */
static int vdyn_mesh_surface_of(const vdyn_mesh_road *r, long t, double x, double y,
                                vdyn_surface_point *out)
{
    const double *n = r->normals + 3 * t;
    double z;
    if (!vdyn_plane_height(r->vertices + 9 * t, n, x, y, &z)) {
        return 0;
    }
    out->height = z;
    out->normal[0] = n[0];
    out->normal[1] = n[1];
    out->normal[2] = n[2];
    out->gradient[0] = -n[0] / n[2];
    out->gradient[1] = -n[1] / n[2];
    out->mu = vdyn_mesh_mu_over(r, r->mu[t], x, y);
    return 1;
}

/* The faces on the vertical ray at (x, y) (`for_each_on_ray`): with `near` 0 the highest;
 * with `near` 1 the highest at or below z_ref, else the lowest above. Returns the face or -1. */
static long vdyn_mesh_ray(const vdyn_mesh_road *r, double x, double y, int near, double z_ref)
{
    long best = -1, below = -1, above = -1;
    double z_best = 0.0, z_below = 0.0, z_above = 0.0;
    unsigned int k, first, last;
    long c;
    if (!vdyn_mesh_contains(r, x, y)) {
        return -1;
    }
    c = (long)vdyn_mesh_cell_index(r->y0, r->cell, r->ny, y) * r->nx +
        vdyn_mesh_cell_index(r->x0, r->cell, r->nx, x);
    first = r->cell_start[c];
    last = r->cell_start[c + 1];
    for (k = first; k < last; ++k) {
        long t = (long)r->cell_items[k];
        const double *b = r->bounds + 6 * t;
        double z;
        if (r->vertical[t] || x < b[0] || x > b[1] || y < b[2] || y > b[3]) {
            continue;
        }
        if (!vdyn_triangle_contains_xy(r->vertices + 9 * t, x, y) ||
            !vdyn_plane_height(r->vertices + 9 * t, r->normals + 3 * t, x, y, &z)) {
            continue;
        }
        if (!near) {
            if (best < 0 || z > z_best) {
                best = t;
                z_best = z;
            }
        } else if (z <= z_ref) {
            if (below < 0 || z > z_below) {
                below = t;
                z_below = z;
            }
        } else if (above < 0 || z < z_above) {
            above = t;
            z_above = z;
        }
    }
    if (!near) {
        return best;
    }
    return below >= 0 ? below : above;
}

int vdyn_mesh_road_surface(const vdyn_mesh_road *road, double x, double y,
                           vdyn_surface_point *out)
{
    long t = vdyn_mesh_ray(road, x, y, 0, 0.0);
    return t >= 0 && vdyn_mesh_surface_of(road, t, x, y, out);
}

int vdyn_mesh_road_surface_near(const vdyn_mesh_road *road, double x, double y, double z,
                                vdyn_surface_point *out)
{
    long t = vdyn_mesh_ray(road, x, y, 1, z);
    return t >= 0 && vdyn_mesh_surface_of(road, t, x, y, out);
}
