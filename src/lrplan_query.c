/* lrplan_query.c - reading the long-range plan; see lrplan.h. */
#include "lrplan.h"

uint32_t lp_cost_at(const lp_out_t *plan, double wx, double wy)
{
    if (!plan) return LP_UNREACHABLE;
    const int32_t c = hp_cell_of_world(plan->centre_x_m, plan->centre_y_m, wx, wy);
    if (c < 0 || c >= HP_CELLS) return LP_UNREACHABLE;
    return plan->cost_to_goal[c];
}
