#ifndef meltdem_source_level_set_level_set_postprocessors_h
#define meltdem_source_level_set_level_set_postprocessors_h

// Measures of a level set field phi (private to source/level_set): its
// volume and range, the sharp phase {phi > 1/2} in 2D, the area where the
// sharp phase and a reference shape disagree. phi must be ghosted.
#include <meltdem/level_set/level_set_solver.h>

#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <tuple>

namespace MeltDEM::LevelSet
{
  using namespace dealii;

  /// Volume int phi dx (quadrature of @p mf, degree + 1 points), the
  /// smallest and largest DoF value, at time @p t (collective).
  template <int dim, int degree>
  LevelSetStatistics
  volume_statistics(const MatrixFree<dim, double>                    &mf,
                    const LinearAlgebra::distributed::Vector<double> &phi,
                    const double                                      t);

  /**
   * 2D: area and length of the sharp phase {phi > 1/2} and the lowest and
   * highest point of its boundary, by marching squares on 4p x 4p
   * subsquares of every cell (phi interpolated linearly along the subsquare
   * edges): noise in the bulk, which int |grad phi| dx would count, stays
   * out (collective).
   */
  template <int dim>
  std::tuple<double, double, double, double>
  sharp_phase_area_and_length(
    const Mapping<dim>                               &mapping,
    const FE_Q<dim>                                  &fe,
    const DoFHandler<dim>                            &dof,
    const LinearAlgebra::distributed::Vector<double> &phi);

  /// Area (volume) where {phi > 1/2} and {d < 0} disagree, by a 6^dim
  /// midpoint rule per cell (collective).
  template <int dim>
  double
  sharp_shape_error(const Mapping<dim>                               &mapping,
                    const FE_Q<dim>                                  &fe,
                    const DoFHandler<dim>                            &dof,
                    const LinearAlgebra::distributed::Vector<double> &phi,
                    const Function<dim>                              &d);
} // namespace MeltDEM::LevelSet

#endif
