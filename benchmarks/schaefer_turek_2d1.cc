// Schaefer-Turek 2D-1 (Re = 20, steady): c_D, c_L and the pressure
// difference of the body-fitted cylinder against the fine-grid reference,
// with the wall time, for a range of global refinements of deal.II's
// channel_with_cylinder mesh, Taylor-Hood Q_k/Q_(k-1) (k = 2 or 3), by two
// methods: steady Navier-Stokes by damped inexact Newton ("newton",
// residual reduced by 1e-6), and BDF2 time stepping from rest at Courant
// number 1 to t = 8 s, about one flow-through time ("bdf2"). CSV on
// standard output:
//   schaefer_turek_2d1 [FIRST_REFINEMENT=0] [LAST_REFINEMENT=2] [DEGREE=2]
//                      [METHODS=newton,bdf2]
#include <meltdem/flow/navier_stokes_solver.h>
#include <meltdem/flow/schaefer_turek_2d1.h>

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "benchmark_arguments.h"

using namespace dealii;
using namespace MeltDEM::Flow;

namespace ST = MeltDEM::Flow::SchaeferTurek2D1;

template <int degree>
int
run(const unsigned int first,
    const unsigned int last,
    const std::string &methods)
{
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  for (unsigned int refinement = first; refinement <= last; ++refinement)
    for (const std::string method : {"newton", "bdf2"})
      if (methods.find(method) != std::string::npos)
        {
          const auto start = std::chrono::steady_clock::now();
          parallel::distributed::Triangulation<2> mesh(
            MPI_COMM_WORLD,
            Triangulation<2>::limit_level_difference_at_vertices,
            parallel::distributed::Triangulation<
              2>::construct_multigrid_hierarchy);
          GridGenerator::channel_with_cylinder(mesh, 0.03, 2, 2.0, true);
          mesh.refine_global(refinement);
          NavierStokesData data;
          data.viscosity       = 1e-3;
          data.density         = 1;
          data.max_iterations  = 3000;
          data.velocity_degree = degree;
          NavierStokesSolver<2, degree> solver(mesh, data);
          ST::set_boundary_conditions(solver);
          solver.setup();
          SolverInfo info;
          try
            {
              if (method == "newton")
                info = solver.solve_navier_stokes(200, 1e-6);
              else
                {
                  const double h = solver.cell_size(), end = 8;
                  while (solver.time() < end * (1 - 1e-12))
                    {
                      double dt = solver.courant_time_step(1.);
                      if (!std::isfinite(dt))
                        dt = h / (2 * ST::peak_velocity);
                      const SolverInfo step =
                        solver.advance(std::min(dt, end - solver.time()));
                      info.iterations += step.iterations;
                      ++info.nonlinear_steps;
                    }
                }
            }
          catch (const std::exception &e)
            {
              if (root)
                std::fprintf(stderr,
                             "schaefer_turek_2d1: refinement %u: %s\n",
                             refinement,
                             e.what());
              return 3;
            }
          const auto   result = ST::coefficients(solver);
          const double c_D = result.drag, c_L = result.lift,
                       dp      = result.pressure_difference;
          const double seconds = std::chrono::duration<double>(
                                   std::chrono::steady_clock::now() - start)
                                   .count();
          const double e_D = std::abs(c_D / ST::reference_drag - 1),
                       e_L = std::abs(c_L / ST::reference_lift - 1),
                       e_p =
                         std::abs(dp / ST::reference_pressure_difference - 1);
          if (root)
            std::printf(
              "%s,%d,%u,%u,%.8f,%.8f,%.8f,%.3e,%.3e,%.3e,%.3e,%u,%u,%.2f\n",
              method.c_str(),
              degree,
              refinement,
              mesh.n_global_active_cells(),
              c_D,
              c_L,
              dp,
              e_D,
              e_L,
              e_p,
              std::max({e_D, e_L, e_p}),
              info.nonlinear_steps,
              info.iterations,
              seconds);
        }
  return 0;
}



int
main(int argc, char **argv)
{
  const MeltDEM::Benchmarks::Arguments args(
    argc,
    argv,
    "schaefer_turek_2d1",
    "[FIRST [LAST [DEGREE [METHODS]]]]\n  CSV of c_D, c_L and dp of "
    "Schaefer-Turek 2D-1 and their errors against run time, for the "
    "refinements FIRST..LAST (default 0..2), velocity DEGREE 2 or 3 (default "
    "2) and METHODS, a comma list of newton, bdf2 (default both).",
    4);
  const unsigned int first   = args.integer(0, 0, 0, 8, "FIRST");
  const unsigned int last    = args.integer(1, 2, first, 8, "LAST");
  const int          degree  = args.integer(2, 2, 2, 3, "DEGREE");
  const std::string  methods = args.text(3, "newton,bdf2");
  for (std::size_t a = 0, b = 0; a <= methods.size(); a = b + 1)
    {
      b                   = std::min(methods.find(',', a), methods.size());
      const std::string m = methods.substr(a, b - a);
      if (m != "newton" && m != "bdf2")
        args.fail("METHODS: unknown method '" + m + "' (newton, bdf2)");
    }
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf("method,degree,refinement,cells,c_D,c_L,dp,error_c_D,"
                "error_c_L,error_dp,largest_error,nonlinear_or_time_steps,"
                "linear_iterations,seconds\n");
  if (degree == 2)
    return run<2>(first, last, methods);
  if (degree == 3)
    return run<3>(first, last, methods);
  std::fprintf(stderr, "schaefer_turek_2d1: degree must be 2 or 3\n");
  return 2;
}
