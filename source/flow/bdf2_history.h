#ifndef meltdem_flow_bdf2_history_h
#define meltdem_flow_bdf2_history_h

#include "flow_discretization.h"

namespace MeltDEM::Flow
{
  /**
   * Coefficients of the variable-step BDF2 formula
   *   (c0 u^{n+1} - c1 u^n + c2 u^{n-1}) / dt,  w = dt / dt_old,
   *   c0 = (1 + 2w)/(1 + w), c1 = 1 + w, c2 = w^2/(1 + w)
   * (3/2, 2, 1/2 for a constant step; BDF1 1, 1, 0 without an older state)
   * and the extrapolation weight w of u* = (1 + w) u^n - w u^{n-1}.
   */
  struct BDF2Coefficients
  {
    double w = 0, c0 = 1, c1 = 1, c2 = 0;
  };

  /**
   * The time-integration history of the flow: the time of the committed
   * state, the state before it and the step between them. What a restart
   * needs besides the committed state.
   */
  struct BDF2History
  {
    double      time     = 0; ///< of the committed state [s]
    double      last_dt  = 0; ///< the step that led to it [s]
    bool        have_old = false;
    BlockVector old_solution; ///< u^{n-1}, p^{n-1} (if have_old)

    BDF2Coefficients
    coefficients(const double dt) const
    {
      BDF2Coefficients c;
      if (have_old)
        {
          c.w  = dt / last_dt;
          c.c0 = (1. + 2. * c.w) / (1. + c.w);
          c.c1 = 1. + c.w;
          c.c2 = c.w * c.w / (1. + c.w);
        }
      return c;
    }
  };
} // namespace MeltDEM::Flow

#endif
