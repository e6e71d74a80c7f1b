/* The flat road (vdyn-runtime/src/road/flat.rs through `AnalyticRoad::surface`): a plane
 * through (0, 0, height0) with grade `slope` along x and cross slope `bank` along y,
 * z = height0 + x tan(slope) + y tan(bank); slope > 0 climbs in +x, bank > 0 lifts the left
 * (+y) side. */

#include "vdyn_runtime.h"

#include <math.h>

int vdyn_flat_road_surface(const vdyn_flat_road *road, double x, double y,
                           vdyn_surface_point *out)
{
    double grade_x, grade_y, norm;
    if (!(isfinite(x) && isfinite(y))) {
        return 0;
    }
    grade_x = tan(road->slope);
    grade_y = tan(road->bank);
    out->height = road->height0 + x * grade_x + y * grade_y;
    out->gradient[0] = grade_x;
    out->gradient[1] = grade_y;
    /* (−∂z/∂x, −∂z/∂y, 1) / ‖·‖, as `SurfacePoint::from_gradient` */
    norm = sqrt(grade_x * grade_x + grade_y * grade_y + 1.0);
    out->normal[0] = -grade_x / norm;
    out->normal[1] = -grade_y / norm;
    out->normal[2] = 1.0 / norm;
    out->mu = road->mu;
    return 1;
}
