// Steady Stokes flow, matrix-free Taylor-Hood Q2/Q1 with multigrid:
// convergence orders on a manufactured solution, the drag of a cylinder in
// a concentric cylinder (body-fitted, residual force), and the same drag by
// Brinkman penalisation of an immersed disk.
#include <meltdem/flow/navier_stokes_solver.h>

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/numerics/vector_tools.h>

#include <cmath>

#include "flow_test_helpers.h"
#include <catch2/catch.hpp>

using namespace dealii;
using namespace MeltDEM::Flow;
using MeltDEM::RigidBodyState;
using MeltDEM::Testing::l2_error;
using MeltDEM::Testing::TaylorGreen;

namespace
{
  /// u = curl psi, psi = sin(pi x) sin(pi y); p = cos(pi x) cos(pi y).
  class ExactVelocity : public Function<2>
  {
  public:
    ExactVelocity()
      : Function<2>(2)
    {
    }
    double
    value(const Point<2> &x, const unsigned int c) const override
    {
      return c == 0 ? M_PI * std::sin(M_PI * x[0]) * std::cos(M_PI * x[1]) :
                      -M_PI * std::cos(M_PI * x[0]) * std::sin(M_PI * x[1]);
    }
  };

  class ExactPressure : public Function<2>
  {
  public:
    double
    value(const Point<2> &x, const unsigned int) const override
    {
      return std::cos(M_PI * x[0]) * std::cos(M_PI * x[1]);
    }
  };

  /// f = -mu Laplace u + grad p, mu = 1 (Laplace u = -2 pi^2 u).
  class Forcing : public Function<2>
  {
  public:
    Forcing()
      : Function<2>(2)
    {
    }
    double
    value(const Point<2> &x, const unsigned int c) const override
    {
      const double grad_p =
        c == 0 ? -M_PI * std::sin(M_PI * x[0]) * std::cos(M_PI * x[1]) :
                 -M_PI * std::cos(M_PI * x[0]) * std::sin(M_PI * x[1]);
      return 2 * M_PI * M_PI * ExactVelocity().value(x, c) + grad_p;
    }
  };

  /// Drag per unit length on a cylinder of radius a at rest in a
  /// concentric cylinder of radius b moving at U (Stokes flow):
  /// F = 4 pi mu U / (ln(b/a) - (b^2 - a^2)/(b^2 + a^2)) (Happel & Brenner,
  /// Low Reynolds number hydrodynamics, 1965).
  double
  annulus_drag(const double a, const double b, const double mu, const double U)
  {
    const double b2 = b * b, a2 = a * a;
    return 4 * M_PI * mu * U / (std::log(b / a) - (b2 - a2) / (b2 + a2));
  }
} // namespace

TEST_CASE("Stokes Q2/Q1 converges at orders 3 (velocity) and 2 (pressure) "
          "with mesh-independent iterations",
          "[flow][stokes]")
{
  std::vector<double>       eu, ep;
  std::vector<unsigned int> iterations;
  for (unsigned int refinement = 3; refinement <= 5; ++refinement)
    {
      parallel::distributed::Triangulation<2> mesh(
        MPI_COMM_WORLD,
        Triangulation<2>::limit_level_difference_at_vertices,
        parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
      GridGenerator::hyper_cube(mesh, 0, 1);
      mesh.refine_global(refinement);
      NavierStokesData data;
      data.viscosity          = 1;
      data.symmetric_gradient = true; // the Laplace form: the drag tests
      NavierStokesSolver<2, 2> solver(mesh, data);
      solver.set_dirichlet(0, std::make_shared<ExactVelocity>());
      solver.set_body_force(std::make_shared<Forcing>());
      solver.setup();
      const SolverInfo info = solver.solve();
      iterations.push_back(info.iterations);
      eu.push_back(l2_error(solver,
                            solver.velocity_dof_handler(),
                            solver.solution().block(0),
                            ExactVelocity(),
                            mesh));
      ep.push_back(l2_error(solver,
                            solver.pressure_dof_handler(),
                            solver.solution().block(1),
                            ExactPressure(),
                            mesh));
    }
  for (unsigned int k = 1; k < eu.size(); ++k)
    {
      const double order_u = std::log2(eu[k - 1] / eu[k]);
      const double order_p = std::log2(ep[k - 1] / ep[k]);
      INFO("level " << k + 3 << ": velocity error " << eu[k] << " (order "
                    << order_u << "), pressure error " << ep[k] << " (order "
                    << order_p << "), iterations " << iterations[k]);
      CHECK(order_u > 2.8);
      CHECK(order_u < 3.3);
      CHECK(order_p > 1.8);
    }
  INFO("iterations " << iterations[0] << " " << iterations[1] << " "
                     << iterations[2]);
  CHECK(iterations[2] <= iterations[0] + 6);
}

TEST_CASE("Drag of a cylinder in a concentric cylinder: body-fitted residual "
          "force and Brinkman disk against the analytic Stokes value",
          "[flow][stokes][obstacles]")
{
  const double a = 0.25, b = 1, mu = 1, U = 1;
  const double exact = annulus_drag(a, b, mu, U);
  auto         outer =
    std::make_shared<Functions::ConstantFunction<2>>(std::vector<double>{U, 0});

  SECTION("body-fitted")
  {
    parallel::distributed::Triangulation<2> mesh(
      MPI_COMM_WORLD,
      Triangulation<2>::limit_level_difference_at_vertices,
      parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
    GridGenerator::hyper_shell(mesh, Point<2>(), a, b, 8, true);
    mesh.refine_global(3);
    NavierStokesData data;
    data.viscosity = mu;
    NavierStokesSolver<2, 2> solver(mesh, data);
    solver.set_dirichlet(0, std::make_shared<Functions::ZeroFunction<2>>(2));
    solver.set_dirichlet(1, outer);
    solver.setup();
    const SolverInfo   info = solver.solve();
    const Tensor<1, 2> f    = solver.boundary_force(0);
    INFO("iterations " << info.iterations << ", force " << f << ", exact "
                       << exact);
    CHECK(std::abs(f[0] - exact) < 1e-3 * exact);
    CHECK(std::abs(f[1]) < 1e-6 * exact);
  }

  SECTION("Brinkman penalisation")
  {
    parallel::distributed::Triangulation<2> mesh(
      MPI_COMM_WORLD,
      Triangulation<2>::limit_level_difference_at_vertices,
      parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
    GridGenerator::hyper_ball(mesh, Point<2>(), b);
    mesh.refine_global(3);
    for (unsigned int step = 0; step < 3; ++step)
      {
        for (const auto &cell : mesh.active_cell_iterators())
          {
            const double r = cell->center().norm();
            if (std::abs(r - a) < 1.5 * cell->diameter())
              cell->set_refine_flag();
          }
        mesh.execute_coarsening_and_refinement();
      }
    // the penalty error decays like sqrt(eta mu / rho) / a down to the
    // mesh error: 2.2% at eta = 1e-6, 0.1% at 1e-8 (h = 0.009 = a / 27)
    std::vector<double> errors;
    for (const double eta : {1e-6, 1e-8})
      {
        NavierStokesData data;
        data.viscosity = mu;
        data.penalty   = eta;
        NavierStokesSolver<2, 2> solver(mesh, data);
        solver.set_dirichlet(0, outer);
        solver.setup();
        RigidBodyState<2> disk;
        disk.radius = a;
        solver.set_obstacles({disk});
        const SolverInfo info  = solver.solve();
        const auto       loads = solver.obstacle_loads();
        errors.push_back(std::abs(loads[0].force[0] / exact - 1));
        INFO("eta " << eta << ": iterations " << info.iterations << ", h "
                    << solver.cell_size() << ", force " << loads[0].force
                    << ", exact " << exact << ", torque " << loads[0].torque);
        CHECK(std::abs(loads[0].force[1]) < 1e-6 * exact);
        CHECK(std::abs(loads[0].torque[0]) < 1e-6 * exact * a);
      }
    CHECK(errors[0] < 0.03);
    CHECK(errors[1] < 0.005);
    CHECK(errors[1] < errors[0] / 5);
  }
}

namespace
{
  /// Divergence-free u = (s c c, c s c, -2 c c s) (s = sin(pi x_i),
  /// c = cos(pi x_i)), p = cos(pi x) cos(pi y) cos(pi z); with mu = 1,
  /// f = 3 pi^2 u + grad p.
  class ExactVelocity3D : public Function<3>
  {
  public:
    ExactVelocity3D()
      : Function<3>(3)
    {
    }
    double
    value(const Point<3> &x, const unsigned int c) const override
    {
      const double sx = std::sin(M_PI * x[0]), cx = std::cos(M_PI * x[0]);
      const double sy = std::sin(M_PI * x[1]), cy = std::cos(M_PI * x[1]);
      const double sz = std::sin(M_PI * x[2]), cz = std::cos(M_PI * x[2]);
      return c == 0 ? sx * cy * cz : c == 1 ? cx * sy * cz : -2 * cx * cy * sz;
    }
  };

  class ExactPressure3D : public Function<3>
  {
  public:
    double
    value(const Point<3> &x, const unsigned int) const override
    {
      return std::cos(M_PI * x[0]) * std::cos(M_PI * x[1]) *
             std::cos(M_PI * x[2]);
    }
  };

  class Forcing3D : public Function<3>
  {
  public:
    Forcing3D()
      : Function<3>(3)
    {
    }
    double
    value(const Point<3> &x, const unsigned int c) const override
    {
      double grad_p = -M_PI;
      for (unsigned int d = 0; d < 3; ++d)
        grad_p *= d == c ? std::sin(M_PI * x[d]) : std::cos(M_PI * x[d]);
      return 3 * M_PI * M_PI * ExactVelocity3D().value(x, c) + grad_p;
    }
  };
} // namespace

TEST_CASE("Stokes Q2/Q1 in 3D converges at orders 3 (velocity) and 2 "
          "(pressure)",
          "[flow][stokes]")
{
  std::vector<double> eu, ep;
  for (unsigned int refinement = 1; refinement <= 3; ++refinement)
    {
      parallel::distributed::Triangulation<3> mesh(
        MPI_COMM_WORLD,
        Triangulation<3>::limit_level_difference_at_vertices,
        parallel::distributed::Triangulation<3>::construct_multigrid_hierarchy);
      GridGenerator::hyper_cube(mesh, 0, 1);
      mesh.refine_global(refinement);
      NavierStokesData data;
      data.viscosity = 1;
      NavierStokesSolver<3, 2> solver(mesh, data);
      solver.set_dirichlet(0, std::make_shared<ExactVelocity3D>());
      solver.set_body_force(std::make_shared<Forcing3D>());
      solver.setup();
      solver.solve();
      eu.push_back(l2_error(solver,
                            solver.velocity_dof_handler(),
                            solver.solution().block(0),
                            ExactVelocity3D(),
                            mesh));
      ep.push_back(l2_error(solver,
                            solver.pressure_dof_handler(),
                            solver.solution().block(1),
                            ExactPressure3D(),
                            mesh));
    }
  for (unsigned int k = 1; k < eu.size(); ++k)
    {
      const double order_u = std::log2(eu[k - 1] / eu[k]);
      const double order_p = std::log2(ep[k - 1] / ep[k]);
      INFO("level " << k + 1 << ": velocity error " << eu[k] << " (order "
                    << order_u << "), pressure error " << ep[k] << " (order "
                    << order_p << ")");
      // on 2^3 ... 8^3 cells the orders approach 3 and 2 from above/below
      CHECK(order_u > 2.7);
      CHECK(order_u < 3.5);
      CHECK(order_p > 1.7);
    }
}

TEST_CASE("Stokes drag of a sphere in a concentric spherical container (3D, "
          "body-fitted residual force)",
          "[flow][stokes]")
{
  // sphere of radius a at rest, container of radius b moving at U:
  // F = 6 pi mu a U K, K = (1 - l^5) / (1 - 9/4 l + 5/2 l^3 - 9/4 l^5 + l^6),
  // l = a / b (Cunningham 1910, Williams 1915; Happel & Brenner 4-22)
  const double a = 0.25, b = 1, mu = 1, U = 1, l = a / b;
  const double K =
    (1 - std::pow(l, 5)) / (1 - 2.25 * l + 2.5 * std::pow(l, 3) -
                            2.25 * std::pow(l, 5) + std::pow(l, 6));
  const double exact = 6 * M_PI * mu * a * U * K;

  parallel::distributed::Triangulation<3> mesh(
    MPI_COMM_WORLD,
    Triangulation<3>::limit_level_difference_at_vertices,
    parallel::distributed::Triangulation<3>::construct_multigrid_hierarchy);
  GridGenerator::hyper_shell(mesh, Point<3>(), a, b, 6, true);
  mesh.refine_global(3);
  NavierStokesData data;
  data.viscosity = mu;
  NavierStokesSolver<3, 2> solver(mesh, data);
  solver.set_dirichlet(0, std::make_shared<Functions::ZeroFunction<3>>(3));
  solver.set_dirichlet(1,
                       std::make_shared<Functions::ConstantFunction<3>>(
                         std::vector<double>{U, 0, 0}));
  solver.setup();
  const SolverInfo   info = solver.solve();
  const Tensor<1, 3> f    = solver.boundary_force(0);
  INFO("iterations " << info.iterations << ", force " << f << ", exact "
                     << exact << " (K = " << K << ")");
  CHECK(std::abs(f[0] - exact) < 2e-3 * exact); // measured 8e-4
  CHECK(std::abs(f[1]) < 1e-6 * exact);
  CHECK(std::abs(f[2]) < 1e-6 * exact);
}



TEST_CASE("BDF2 Navier-Stokes: the Taylor-Green vortex converges at order 2 "
          "in time",
          "[flow][navier-stokes]")
{
  const double                            rho = 1, nu = 0.1, T = 0.5;
  parallel::distributed::Triangulation<2> mesh(
    MPI_COMM_WORLD,
    Triangulation<2>::limit_level_difference_at_vertices,
    parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
  GridGenerator::hyper_cube(mesh, 0, 1);
  mesh.refine_global(4);
  NavierStokesData data;
  data.density   = rho;
  data.viscosity = rho * nu;
  std::vector<LinearAlgebra::distributed::Vector<double>> finals;
  std::vector<double>                                     errors;
  double                                                  energy = 0;
  for (const double dt : {0.05, 0.025, 0.0125, 0.00625})
    {
      NavierStokesSolver<2, 2> solver(mesh, data);
      solver.set_dirichlet(0, std::make_shared<TaylorGreen>(nu));
      solver.setup();
      solver.set_initial_velocity(TaylorGreen(nu), 0);
      const unsigned int steps = std::lround(T / dt);
      for (unsigned int s = 0; s < steps; ++s)
        solver.advance(dt);
      REQUIRE(std::abs(solver.time() - T) < 1e-12);
      TaylorGreen exact(nu);
      exact.set_time(T);
      errors.push_back(l2_error(solver,
                                solver.velocity_dof_handler(),
                                solver.solution().block(0),
                                exact,
                                mesh));
      finals.push_back(solver.solution().block(0));
      const FlowStatistics stats = solver.statistics();
      energy                     = stats.kinetic_energy;
      INFO("dt " << dt << ": divergence " << stats.divergence_l2);
      CHECK(stats.divergence_l2 < 1e-2 * std::sqrt(2 * energy / rho));
    }
  // ||u(T)||_L2 = F(T) / sqrt(2); E(T) = rho F^2 / 4
  const double        F    = std::exp(-2 * M_PI * M_PI * nu * T);
  const double        norm = F / std::sqrt(2.);
  std::vector<double> changes;
  for (unsigned int k = 0; k + 1 < finals.size(); ++k)
    {
      auto d = finals[k];
      d -= finals[k + 1];
      changes.push_back(d.l2_norm());
    }
  for (unsigned int k = 0; k + 1 < changes.size(); ++k)
    {
      // self-convergence: free of the (fixed) spatial error
      const double order = std::log2(changes[k] / changes[k + 1]);
      INFO("changes " << changes[k] << " " << changes[k + 1] << ", errors "
                      << errors[k] / norm << " " << errors[k + 1] / norm);
      CHECK(order > 1.8);
      CHECK(order < 2.3);
    }
  INFO("relative L2 errors " << errors[0] / norm << " ... "
                             << errors.back() / norm);
  CHECK(errors.back() < 1e-3 * norm);
  CHECK(std::abs(energy - 0.25 * rho * F * F) < 1e-3 * 0.25 * rho * F * F);
}

TEST_CASE("Brinkman sphere in a spherical container (3D, 2744 cells): drag "
          "and torque against the exact values",
          "[flow][brinkman]")
{
  // sphere a = 0.25 at the centre of a container b = 1, mu = 1; the same
  // mesh as parameter_files/flow_sphere_fixed.prm at (2 + 1) refinements.
  // Errors at this resolution (benchmarks/run_sphere_drag.sh: they fall
  // with h, +1.3% drag at 9408 cells): drag +2.8%, torque +4.1%.
  const double a = 0.25, b = 1, l = a / b;
  const auto   make_mesh = [&](parallel::distributed::Triangulation<3> &mesh) {
    GridGenerator::hyper_ball(mesh, Point<3>(), b);
    mesh.refine_global(2);
    for (const auto &cell : mesh.active_cell_iterators())
      if (cell->is_locally_owned() &&
          std::abs(cell->center().norm() - a) < cell->diameter())
        cell->set_refine_flag();
    mesh.execute_coarsening_and_refinement();
  };
  NavierStokesData data;
  data.viscosity      = 1;
  data.penalty        = 1e-7;
  data.max_iterations = 3000;
  RigidBodyState<3> sphere;
  sphere.centre = Point<3>();
  sphere.radius = a;
  {
    // the wall moves at U = 1: F = 6 pi mu a U K (Cunningham, Williams)
    const double K =
      (1 - std::pow(l, 5)) / (1 - 2.25 * l + 2.5 * std::pow(l, 3) -
                              2.25 * std::pow(l, 5) + std::pow(l, 6));
    const double                            exact = 6 * M_PI * a * K;
    parallel::distributed::Triangulation<3> mesh(
      MPI_COMM_WORLD,
      Triangulation<3>::limit_level_difference_at_vertices,
      parallel::distributed::Triangulation<3>::construct_multigrid_hierarchy);
    make_mesh(mesh);
    REQUIRE(mesh.n_global_active_cells() == 2744);
    NavierStokesSolver<3, 2> solver(mesh, data);
    solver.set_dirichlet(0,
                         std::make_shared<Functions::ConstantFunction<3>>(
                           std::vector<double>{1, 0, 0}));
    solver.setup();
    solver.set_obstacles({sphere});
    solver.solve();
    const Tensor<1, 3> F = solver.obstacle_loads()[0].force;
    INFO("drag " << F << " vs " << exact);
    CHECK(std::abs(F[0] - exact) < 0.035 * exact);
    CHECK(std::abs(F[1]) + std::abs(F[2]) < 1e-6 * exact);
  }
  {
    // the sphere spins at omega = 1 in fluid at rest:
    // T = -8 pi mu a^3 omega / (1 - (a/b)^3)
    const double exact = -8 * M_PI * std::pow(a, 3) / (1 - std::pow(l, 3));
    parallel::distributed::Triangulation<3> mesh(
      MPI_COMM_WORLD,
      Triangulation<3>::limit_level_difference_at_vertices,
      parallel::distributed::Triangulation<3>::construct_multigrid_hierarchy);
    make_mesh(mesh);
    NavierStokesSolver<3, 2> solver(mesh, data);
    solver.set_dirichlet(0, std::make_shared<Functions::ZeroFunction<3>>(3));
    solver.setup();
    sphere.angular_velocity[2] = 1;
    solver.set_obstacles({sphere});
    solver.solve();
    const auto load = solver.obstacle_loads()[0];
    INFO("torque " << load.torque << " vs " << exact);
    CHECK(std::abs(load.torque[2] - exact) < 0.05 * std::abs(exact));
    CHECK(load.force.norm() < 1e-6 * std::abs(exact) / a);
  }
}
