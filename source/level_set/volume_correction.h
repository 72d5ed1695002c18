#ifndef meltdem_source_level_set_volume_correction_h
#define meltdem_source_level_set_volume_correction_h

// The volume correction of the level set (private to source/level_set,
// LevelSetData::volume_correction).
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <algorithm>

#include "level_set_postprocessors.h"

namespace MeltDEM::LevelSet
{
  /**
   * phi += lambda g, g the interpolant of phi (1 - phi) (phi clamped to
   * [0, 1]), lambda = (@p target - int phi) / int g: afterwards int phi =
   * @p target exactly, the update being linear in lambda. For the profile
   * phi = 1/(1 + exp(d/eps)), g = eps |grad phi|: the interface moves by
   * lambda eps along its normal, by the same distance everywhere.
   * Collective; phi is left ghosted.
   */
  template <int dim, int degree>
  void
  correct_volume(const MatrixFree<dim, double>              &mf,
                 const AffineConstraints<double>            &constraints,
                 LinearAlgebra::distributed::Vector<double> &phi,
                 const double                                target)
  {
    LinearAlgebra::distributed::Vector<double> g(phi);
    for (unsigned int i = 0; i < g.locally_owned_size(); ++i)
      {
        const double v     = std::clamp(g.local_element(i), 0., 1.);
        g.local_element(i) = v * (1. - v);
      }
    constraints.distribute(g);
    g.update_ghost_values();
    phi.update_ghost_values();
    const double g_integral = volume_statistics<dim, degree>(mf, g, 0).volume;
    const double phi_integral =
      volume_statistics<dim, degree>(mf, phi, 0).volume;
    if (g_integral > 0)
      phi.add((target - phi_integral) / g_integral, g);
    phi.update_ghost_values();
  }
} // namespace MeltDEM::LevelSet

#endif
