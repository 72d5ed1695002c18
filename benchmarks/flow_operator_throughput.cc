// Throughput of the matrix-free flow operators beside a plain matrix-free
// Laplacian of the same degree (Q2) on the same mesh, in the same run, and
// the cost of one BDF2 time step (lid-driven cavity, Re = 100, Courant
// number 1), for 3D meshes of 8^3 and 16^3 cells. CSV on standard output:
//   flow_operator_throughput [REPEATS=5]
// Rows: kind laplacian (scalar Q2), momentum_convective (the velocity block
// of a BDF2 step: reaction rho c0/dt, viscosity and the Oseen convection),
// pressure_gradient (B^T p: the pressure coupled into the velocity space;
// DoFs counted: its rows, the velocity), stokes_system (velocity and pressure),
// bdf2_step (one time step: FGMRES iterations, seconds). dofs_per_second counts
// the DoFs of the operator's space per application (per step for bdf2_step);
// ratio_to_laplacian is the operator's DoF rate over the Laplacian's: the
// median over REPEATS pairs of timings, the Laplacian and the operator timed
// back to back in each pair (the machine is shared: a slow phase then hits
// both).
#include <meltdem/flow/navier_stokes_solver.h>

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/matrix_free/matrix_free.h>
#include <deal.II/matrix_free/operators.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "benchmark_arguments.h"

using namespace dealii;
using namespace MeltDEM::Flow;

namespace
{
  using DoFVector = LinearAlgebra::distributed::Vector<double>;

  /// Median over @p repeats of the seconds per call of @p f (each timing
  /// repeats f until it has run 0.3 s).
  double
  seconds_per_call(const std::function<void()> &f, const unsigned int repeats)
  {
    std::vector<double> t;
    for (unsigned int r = 0; r < repeats; ++r)
      {
        unsigned int n     = 0;
        const auto   start = std::chrono::steady_clock::now();
        double       s     = 0;
        do
          {
            f();
            ++n;
            s = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                              start)
                  .count();
          }
        while (s < 0.3);
        t.push_back(s / n);
      }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
  }

  /// Seconds per call of @p reference and of @p f, timed alternately
  /// @p repeats times (0.3 s each): the medians of both and the median of
  /// the pairwise ratios t_reference / t_f.
  std::array<double, 3>
  paired_seconds(const std::function<void()> &reference,
                 const std::function<void()> &f,
                 const unsigned int           repeats)
  {
    std::vector<double> a, b, ratio;
    for (unsigned int r = 0; r < repeats; ++r)
      {
        a.push_back(seconds_per_call(reference, 1));
        b.push_back(seconds_per_call(f, 1));
        ratio.push_back(a.back() / b.back());
      }
    const auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    return {{median(a), median(b), median(ratio)}};
  }

  /// Lid velocity (1, 0, 0) on the face y = 1 (id 3 of a colorized cube).
  class Lid : public Function<3>
  {
  public:
    Lid()
      : Function<3>(3)
    {
    }
    double
    value(const Point<3> &, const unsigned int c) const override
    {
      return c == 0 ? 1. : 0.;
    }
  };
} // namespace

int
main(int argc, char **argv)
{
  const MeltDEM::Benchmarks::Arguments args(
    argc,
    argv,
    "flow_operator_throughput",
    "[REPEATS]\n  CSV of operator evaluations per second (3D Q2/Q1, 8^3 and 16^3 "
    "cells) against a plain Laplacian; REPEATS (default 5) timings each.",
    1);
  const unsigned int repeats = args.integer(0, 5, 1, 1000, "REPEATS");
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::printf("dim,cells,kind,dofs,iterations,seconds,dofs_per_second,"
              "ratio_to_laplacian\n");
  for (const unsigned int refinement : {3u, 4u})
    {
      parallel::distributed::Triangulation<3> mesh(
        MPI_COMM_WORLD,
        Triangulation<3>::limit_level_difference_at_vertices,
        parallel::distributed::Triangulation<3>::construct_multigrid_hierarchy);
      GridGenerator::hyper_cube(mesh, 0, 1, true);
      mesh.refine_global(refinement);
      const unsigned int cells = mesh.n_global_active_cells();

      // the plain Laplacian: scalar Q2, same quadrature, same mapping degree
      FE_Q<3>       fe(2);
      DoFHandler<3> dofs(mesh);
      MappingQ<3>   mapping(2);
      dofs.distribute_dofs(fe);
      AffineConstraints<double> constraints;
      constraints.close();
      auto mf = std::make_shared<MatrixFree<3, double>>();
      typename MatrixFree<3, double>::AdditionalData ad;
      ad.tasks_parallel_scheme = MatrixFree<3, double>::AdditionalData::none;
      ad.mapping_update_flags  = update_gradients | update_JxW_values;
      mf->reinit(mapping, dofs, constraints, QGauss<1>(3), ad);
      MatrixFreeOperators::LaplaceOperator<3, 2, 3, 1, DoFVector> laplace;
      laplace.initialize(mf);
      DoFVector x, y;
      mf->initialize_dof_vector(x);
      mf->initialize_dof_vector(y);
      x                                = 1.;
      const unsigned int n_laplace     = dofs.n_dofs();
      const auto         apply_laplace = [&] { laplace.vmult(y, x); };

      NavierStokesData data;
      data.density   = 1;
      data.viscosity = 1e-2; // Re = 100 with the unit lid and cavity
      NavierStokesSolver<3, 2> solver(mesh, data);
      for (const types::boundary_id id : {0, 1, 2, 4, 5})
        solver.set_dirichlet(id,
                             std::make_shared<Functions::ZeroFunction<3>>(3));
      solver.set_dirichlet(3, std::make_shared<Lid>());
      solver.setup();
      // a few steps so that the flow, the convection field and rho c0/dt
      // are those of a running simulation
      double       dt = solver.cell_size() / 2;
      unsigned int it = 0;
      for (unsigned int s = 0; s < 3; ++s)
        {
          solver.advance(dt);
          dt = std::min(solver.courant_time_step(1.), 4 * dt);
        }
      LinearAlgebra::distributed::BlockVector<double> X, Y;
      solver.initialize_vector(X);
      solver.initialize_vector(Y);
      X                     = 1.;
      const unsigned int nu = X.block(0).size(), np = X.block(1).size();
      const auto         m = paired_seconds(
        apply_laplace,
        [&] { solver.vmult_momentum(Y.block(0), X.block(0)); },
        repeats);
      const auto st = paired_seconds(
        apply_laplace,
        [&] { solver.vmult(Y, X); },
        repeats);
      const auto pg = paired_seconds(
        apply_laplace,
        [&] { solver.vmult_pressure_gradient(Y.block(0), X.block(1)); },
        repeats);
      std::printf("3,%u,laplacian,%u,,%.4e,%.4e,1\n",
                  cells,
                  n_laplace,
                  m[0],
                  n_laplace / m[0]);
      std::printf("3,%u,momentum_convective,%u,,%.4e,%.4e,%.3f\n",
                  cells,
                  nu,
                  m[1],
                  nu / m[1],
                  m[2] * nu / n_laplace);
      std::printf("3,%u,pressure_gradient,%u,,%.4e,%.4e,%.3f\n",
                  cells,
                  nu,
                  pg[1],
                  nu / pg[1],
                  pg[2] * nu / n_laplace);
      std::printf("3,%u,stokes_system,%u,,%.4e,%.4e,%.3f\n",
                  cells,
                  nu + np,
                  st[1],
                  (nu + np) / st[1],
                  st[2] * (nu + np) / n_laplace);
      std::vector<double> step_seconds;
      for (unsigned int r = 0; r < repeats; ++r)
        {
          const auto       start = std::chrono::steady_clock::now();
          const SolverInfo info  = solver.advance(dt);
          step_seconds.push_back(std::chrono::duration<double>(
                                   std::chrono::steady_clock::now() - start)
                                   .count());
          it = info.iterations;
          dt = solver.courant_time_step(1.);
        }
      std::sort(step_seconds.begin(), step_seconds.end());
      const double s_t = step_seconds[step_seconds.size() / 2];
      std::printf("3,%u,bdf2_step,%u,%u,%.4e,%.4e,\n",
                  cells,
                  nu + np,
                  it,
                  s_t,
                  (nu + np) / s_t);
    }
  return 0;
}
