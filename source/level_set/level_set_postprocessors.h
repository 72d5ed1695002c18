#ifndef meltdem_source_level_set_level_set_postprocessors_h
#define meltdem_source_level_set_level_set_postprocessors_h

// Measures of a level set field phi (private to source/level_set): its
// volume and range, the sharp phase {phi > 1/2}, the area where the
// sharp phase and a reference shape disagree, weighted integrals of phi.
// phi must be ghosted.
#include <meltdem/level_set/level_set_solver.h>

#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/matrix_free/matrix_free.h>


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

  /// The sharp phase {phi > 1/2}: its measure, boundary and moments.
  template <int dim>
  struct SharpPhase
  {
    double volume = 0; ///< area (2D) or volume (3D) [m^dim]
    /// length (2D) or area (3D) of the interface phi = 1/2 [m^(dim-1)]
    double length = 0;
    /// lowest and highest point of the interface along the direction up
    /// [m]
    double         lowest = 0, highest = 0;
    Point<dim>     centroid; ///< int_{phi > 1/2} x dx / volume [m]
    Tensor<1, dim> velocity; ///< int_{phi > 1/2} u dx / volume [m/s]
  };

  /**
   * The sharp phase {phi > 1/2} on 4p x 4p (x 4p) subcells of every cell
   * of the lattice of the unit cell: in 2D marching squares (phi linear
   * along the subsquare edges; the polygon's area, centroid and boundary
   * length exactly, the velocity bilinear in the subsquare at the polygon's
   * centroid); in 3D marching tetrahedra (six per subcube around its
   * diagonal, phi and u linear in each: the part's volume, centroid, int u
   * and the area of the plane piece exactly). Noise in the bulk, which
   * int |grad phi| dx would count, and the outer half of the diffuse
   * profile, which the phi-weighted moments count, stay out. The centroid
   * and velocity are those of the bubble benchmark of Hysing et al. (IJNMF
   * 60 (2009) 1259): means over the bubble's region. The velocity (a vector
   * field on @p velocity_dofs, the same mesh, ghosted for the locally owned
   * cells) is optional. @p up: the unit vector along which the lowest and
   * highest point of the interface are measured (collective).
   */
  template <int dim>
  SharpPhase<dim>
  sharp_phase(const Mapping<dim>                               &mapping,
              const FE_Q<dim>                                  &fe,
              const DoFHandler<dim>                            &dof,
              const LinearAlgebra::distributed::Vector<double> &phi,
              const DoFHandler<dim>                            *velocity_dofs,
              const LinearAlgebra::distributed::Vector<double> *velocity,
              const Tensor<1, dim>                             &up);

  /// Area (volume) where {phi > 1/2} and {d < 0} disagree, by a 6^dim
  /// midpoint rule per cell (collective).
  template <int dim>
  double
  sharp_shape_error(const Mapping<dim>                               &mapping,
                    const FE_Q<dim>                                  &fe,
                    const DoFHandler<dim>                            &dof,
                    const LinearAlgebra::distributed::Vector<double> &phi,
                    const Function<dim>                              &d);

  /// int phi w dx for a weight @p w, by a (p + 2)-point Gauss rule per cell
  /// (collective).
  template <int dim>
  double
  weighted_volume(const Mapping<dim>                               &mapping,
                  const FE_Q<dim>                                  &fe,
                  const DoFHandler<dim>                            &dof,
                  const LinearAlgebra::distributed::Vector<double> &phi,
                  const Function<dim>                              &w);
} // namespace MeltDEM::LevelSet

#endif
