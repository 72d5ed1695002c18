#ifndef meltdem_tests_flow_test_helpers_h
#define meltdem_tests_flow_test_helpers_h

#include <meltdem/flow/navier_stokes_solver.h>

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <cmath>
#include <tuple>
#include <vector>

namespace MeltDEM::Testing
{
  using namespace dealii;

  /// ||v - reference||_L2 of a field of @p solver's mesh (QGauss(degree + 2)).
  template <int dim, int degree>
  double
  l2_error(const Flow::NavierStokesSolver<dim, degree>            &solver,
           const DoFHandler<dim>                            &dofs,
           const LinearAlgebra::distributed::Vector<double> &v,
           const Function<dim>                              &reference,
           const parallel::distributed::Triangulation<dim>  &mesh)
  {
    Vector<float> cellwise(mesh.n_active_cells());
    VectorTools::integrate_difference(solver.mapping(),
                                      dofs,
                                      v,
                                      reference,
                                      cellwise,
                                      QGauss<dim>(degree + 2),
                                      VectorTools::L2_norm);
    return VectorTools::compute_global_error(mesh,
                                             cellwise,
                                             VectorTools::L2_norm);
  }

  /// Taylor-Green vortex, an exact solution of the Navier-Stokes equations
  /// without forcing (period 2 in x and y):
  /// u = (sin(pi x) cos(pi y), -cos(pi x) sin(pi y)) F(t),
  /// F = exp(-2 pi^2 nu t), p = rho/4 (cos(2 pi x) + cos(2 pi y)) F^2.
  class TaylorGreen : public Function<2>
  {
  public:
    explicit TaylorGreen(const double nu)
      : Function<2>(2)
      , nu(nu)
    {
    }
    double
    value(const Point<2> &x, const unsigned int c) const override
    {
      const double F = std::exp(-2 * M_PI * M_PI * nu * this->get_time());
      return F * (c == 0 ? std::sin(M_PI * x[0]) * std::cos(M_PI * x[1]) :
                           -std::cos(M_PI * x[0]) * std::sin(M_PI * x[1]));
    }

  private:
    const double nu;
  };

  /// Make the face pairs (lower id, upper id, direction) of a colorized
  /// coarse mesh periodic (before refinement).
  template <int dim>
  void
  make_periodic(
    parallel::distributed::Triangulation<dim>                      &mesh,
    const std::vector<std::tuple<unsigned int, unsigned int, int>> &pairs)
  {
    std::vector<GridTools::PeriodicFacePair<
      typename parallel::distributed::Triangulation<dim>::cell_iterator>>
      faces;
    for (const auto &[lower, upper, direction] : pairs)
      GridTools::collect_periodic_faces(mesh, lower, upper, direction, faces);
    mesh.add_periodicity(faces);
  }
} // namespace MeltDEM::Testing

#endif
