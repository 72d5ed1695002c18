// Steady Navier-Stokes by damped inexact Newton (NavierStokesSolver::
// solve_navier_stokes): Kovasznay flow (exact solution) at orders k + 1 for
// Q2/Q1 and Q3/Q2, undamped Newton's quadratic convergence (a check of the
// Jacobian), and Schaefer-Turek 2D-1 (Re = 20) inside the accepted
// intervals.
#include <meltdem/flow/schaefer_turek_2d1.h>
#include <meltdem/flow/navier_stokes_solver.h>

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>

#include <cmath>
#include <vector>

#include "flow_test_helpers.h"
#include <catch2/catch.hpp>

using namespace dealii;
using namespace MeltDEM::Flow;
using MeltDEM::Testing::l2_error;

namespace
{
  /// Kovasznay (1948): u = 1 - e^(l x) cos(2 pi y),
  /// v = l / (2 pi) e^(l x) sin(2 pi y), p = (1 - e^(2 l x)) / 2 (+ const),
  /// l = Re/2 - sqrt(Re^2/4 + 4 pi^2), nu = 1/Re, rho = 1, no forcing.
  class Kovasznay : public Function<2>
  {
  public:
    explicit Kovasznay(const double Re)
      : Function<2>(2)
      , l(Re / 2 - std::sqrt(Re * Re / 4 + 4 * M_PI * M_PI))
    {
    }
    double
    value(const Point<2> &x, const unsigned int c) const override
    {
      const double e = std::exp(l * x[0]);
      return c == 0 ? 1 - e * std::cos(2 * M_PI * x[1]) :
                      l / (2 * M_PI) * e * std::sin(2 * M_PI * x[1]);
    }

  private:
    const double l;
  };

  struct KovasznayResult
  {
    double       error;
    unsigned int steps;
  };

  /// Velocity L2 error on [-0.5, 1] x [-0.5, 1.5] of 3 x 4 cells refined
  /// @p refinements times.
  template <int degree>
  KovasznayResult
  solve_kovasznay(const unsigned int refinements,
                  const double       relaxation,
                  const double       tolerance,
                  const double       linear_reduction = 0.1)
  {
    const double                            Re = 40;
    parallel::distributed::Triangulation<2> mesh(
      MPI_COMM_WORLD,
      Triangulation<2>::limit_level_difference_at_vertices,
      parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
    GridGenerator::subdivided_hyper_rectangle(mesh,
                                              {3, 4},
                                              Point<2>(-0.5, -0.5),
                                              Point<2>(1, 1.5));
    mesh.refine_global(refinements);
    NavierStokesData data;
    data.velocity_degree         = degree;
    data.density                 = 1;
    data.viscosity               = 1 / Re;
    data.newton_relaxation       = relaxation;
    data.newton_linear_reduction = linear_reduction;
    NavierStokesSolver<2, degree> solver(mesh, data);
    solver.set_dirichlet(0, std::make_shared<Kovasznay>(Re));
    solver.setup();
    const SolverInfo info = solver.solve_navier_stokes(100, tolerance);
    return {l2_error(solver,
                     solver.velocity_dof_handler(),
                     solver.solution().block(0),
                     Kovasznay(Re),
                     mesh),
            info.nonlinear_steps};
  }

} // namespace

TEST_CASE("Steady Navier-Stokes by Newton: Kovasznay flow (Re = 40) at "
          "orders 3 (Q2/Q1) and 4 (Q3/Q2)",
          "[flow][navier-stokes][steady]")
{
  std::vector<double> e2, e3;
  for (unsigned int r = 1; r <= 3; ++r)
    {
      const KovasznayResult q2 = solve_kovasznay<2>(r, 4, 1e-8);
      const KovasznayResult q3 = solve_kovasznay<3>(r, 4, 1e-8);
      INFO("refinement " << r << ": Q2 error " << q2.error << " (" << q2.steps
                         << " Newton steps), Q3 " << q3.error << " ("
                         << q3.steps << ")");
      CHECK(q2.steps < 60);
      CHECK(q3.steps < 60);
      e2.push_back(q2.error);
      e3.push_back(q3.error);
    }
  for (unsigned int k = 1; k < e2.size(); ++k)
    {
      const double o2 = std::log2(e2[k - 1] / e2[k]);
      const double o3 = std::log2(e3[k - 1] / e3[k]);
      INFO("orders Q2 " << o2 << ", Q3 " << o3 << "; errors " << e2[k] << ", "
                        << e3[k]);
      CHECK(o2 > 2.7);
      CHECK(o2 < 3.4);
      CHECK(o3 > 3.7);
      CHECK(o3 < 4.5);
    }
}

TEST_CASE("Undamped Newton converges quadratically (a check of its "
          "Jacobian) to the damped iteration's steady state",
          "[flow][navier-stokes][steady]")
{
  const KovasznayResult damped = solve_kovasznay<2>(2, 4, 1e-10);
  // exact linear solves (an inexact step with reduction eta converges
  // only linearly, at rate eta)
  const KovasznayResult newton = solve_kovasznay<2>(2, 0, 1e-10, 1e-10);
  INFO("damped: " << damped.steps << " steps, error " << damped.error
                  << "; undamped: " << newton.steps << " steps, error "
                  << newton.error);
  // residual 1e-10 of the Stokes state's: quadratic convergence needs about
  // 5 steps (a wrong Jacobian converges linearly: the inexact steps above,
  // linear at rate 0.1, needed 11)
  CHECK(newton.steps <= 6);
  CHECK(std::abs(newton.error / damped.error - 1) < 1e-6);
}

TEST_CASE("Schaefer-Turek 2D-1 (Re = 20), steady Newton, Q3/Q2 on "
          "channel_with_cylinder refined twice: c_D, c_L and dp inside the "
          "accepted intervals",
          "[flow][navier-stokes][steady]")
{
  parallel::distributed::Triangulation<2> mesh(
    MPI_COMM_WORLD,
    Triangulation<2>::limit_level_difference_at_vertices,
    parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
  GridGenerator::channel_with_cylinder(mesh, 0.03, 2, 2.0, true);
  mesh.refine_global(2);
  NavierStokesData data;
  data.velocity_degree = 3;
  data.viscosity       = 1e-3;
  data.density         = 1;
  data.max_iterations  = 3000;
  NavierStokesSolver<2, 3> solver(mesh, data);
  namespace ST = SchaeferTurek2D1;
  ST::set_boundary_conditions(solver);
  solver.setup();
  solver.solve_navier_stokes(200, 1e-6);
  const auto   result = ST::coefficients(solver);
  const double c_D = result.drag, c_L = result.lift,
               dp = result.pressure_difference;
  INFO("c_D " << c_D << ", c_L " << c_L << ", dp " << dp);
  // accepted intervals (Schaefer & Turek 1996; validation.md)
  CHECK(c_D > 5.57);
  CHECK(c_D < 5.59);
  CHECK(c_L > 0.0104);
  CHECK(c_L < 0.0110);
  CHECK(dp > 0.1172);
  CHECK(dp < 0.1176);
  // and the fine-grid reference within 0.05%
  CHECK(std::abs(c_D / ST::reference_drag - 1) < 5e-4);
  CHECK(std::abs(c_L / ST::reference_lift - 1) < 5e-4);
  CHECK(std::abs(dp / ST::reference_pressure_difference - 1) < 5e-4);
}
