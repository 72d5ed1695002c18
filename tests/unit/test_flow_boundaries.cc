// Boundary conditions of the flow solver beyond prescribed velocities:
// periodic faces (also with hanging nodes on them and in two directions)
// and free slip, against exact channel flows that Q2 represents exactly,
// and a periodic Taylor-Green vortex (no Dirichlet boundary at all); the
// transfer of the flow state over mesh changes.
#include <meltdem/flow/navier_stokes_solver.h>

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <cmath>

#include "flow_test_helpers.h"
#include <catch2/catch.hpp>

using namespace dealii;
using namespace MeltDEM::Flow;
using MeltDEM::Testing::l2_error;
using MeltDEM::Testing::make_periodic;
using MeltDEM::Testing::TaylorGreen;

namespace
{
  /// u_x(y) of a channel 0 < y < H driven by the force per volume G:
  /// no slip at both walls: G / (2 mu) y (H - y); free slip at y = H:
  /// G / mu (H y - y^2 / 2).
  template <int dim>
  class ChannelProfile : public Function<dim>
  {
  public:
    ChannelProfile(const double G,
                   const double mu,
                   const double H,
                   const bool   free_top)
      : Function<dim>(dim)
      , G(G)
      , mu(mu)
      , H(H)
      , free_top(free_top)
    {
    }
    double
    value(const Point<dim> &x, const unsigned int c) const override
    {
      if (c != 0)
        return 0;
      const double y = x[1];
      return free_top ? G / mu * (H * y - 0.5 * y * y) :
                        G / (2 * mu) * y * (H - y);
    }

  private:
    const double G, mu, H;
    const bool   free_top;
  };

  /// Box [0, 2] x [0, 1] (x [0, 1]) with faces colorized 0 ... 2 dim - 1,
  /// periodic in x (and z), refined uniformly and once more where
  /// |x - 1| < @p refined_half_width (hanging nodes inside; at the periodic
  /// faces too if the half width exceeds 1 - h).
  template <int dim>
  void
  make_periodic_box(parallel::distributed::Triangulation<dim> &mesh,
                    const double refined_half_width = 0.3)
  {
    std::vector<unsigned int> cells(dim, 2);
    cells[0] = 4;
    Point<dim> upper;
    for (int d = 0; d < dim; ++d)
      upper[d] = d == 0 ? 2 : 1;
    GridGenerator::subdivided_hyper_rectangle(mesh,
                                              cells,
                                              Point<dim>(),
                                              upper,
                                              true);
    std::vector<std::tuple<unsigned int, unsigned int, int>> pairs = {
      {0, 1, 0}};
    if (dim == 3)
      pairs.emplace_back(4, 5, 2);
    make_periodic(mesh, pairs);
    mesh.refine_global(dim == 2 ? 2 : 1);
    for (const auto &cell : mesh.active_cell_iterators())
      if (cell->is_locally_owned() &&
          std::abs(cell->center()[0] - 1) < refined_half_width)
        cell->set_refine_flag();
    mesh.execute_coarsening_and_refinement();
  }

  template <int dim>
  void
  check_channel(const bool free_top)
  {
    const double                              G = 3, mu = 0.5, H = 1;
    parallel::distributed::Triangulation<dim> mesh(
      MPI_COMM_WORLD,
      Triangulation<dim>::limit_level_difference_at_vertices,
      parallel::distributed::Triangulation<dim>::construct_multigrid_hierarchy);
    make_periodic_box(mesh);
    NavierStokesData data;
    data.viscosity = mu;
    NavierStokesSolver<dim, 2> solver(mesh, data);
    solver.set_periodic(0, 1, 0);
    if (dim == 3)
      solver.set_periodic(4, 5, 2);
    solver.set_dirichlet(2,
                         std::make_shared<Functions::ZeroFunction<dim>>(dim));
    if (free_top)
      solver.set_free_slip(3);
    else
      solver.set_dirichlet(3,
                           std::make_shared<Functions::ZeroFunction<dim>>(dim));
    std::vector<double> force(dim, 0.);
    force[0] = G;
    solver.set_body_force(
      std::make_shared<Functions::ConstantFunction<dim>>(force));
    solver.setup();
    const SolverInfo info = solver.solve();

    const ChannelProfile<dim> exact(G, mu, H, free_top);
    const double              error = l2_error(solver,
                                  solver.velocity_dof_handler(),
                                  solver.solution().block(0),
                                  exact,
                                  mesh);
    const double              norm  = l2_error(solver,
                                 solver.velocity_dof_handler(),
                                 solver.solution().block(0),
                                 Functions::ZeroFunction<dim>(dim),
                                 mesh);
    // the pressure balances nothing: zero (zero mean, no outflow)
    const double pressure = l2_error(solver,
                                     solver.pressure_dof_handler(),
                                     solver.solution().block(1),
                                     Functions::ZeroFunction<dim>(),
                                     mesh);
    INFO(dim << "D, " << (free_top ? "free slip" : "no slip")
             << " top: relative velocity error " << error / norm
             << ", pressure " << pressure << ", iterations "
             << info.iterations);
    // Q2 holds the parabola: only the solver tolerance (1e-10) remains
    CHECK(error < 1e-8 * norm);
    CHECK(pressure < 1e-8 * G * H);
  }
} // namespace

TEST_CASE("Periodic channel driven by a body force: exact Poiseuille profile "
          "with no slip, half profile with a free-slip top (2D and 3D)",
          "[flow][boundaries]")
{
  check_channel<2>(false);
  check_channel<2>(true);
  check_channel<3>(false);
  check_channel<3>(true);
}

TEST_CASE("Hanging nodes on a periodic face stop the setup with a message",
          "[flow][boundaries]")
{
  parallel::distributed::Triangulation<2> mesh(
    MPI_COMM_WORLD,
    Triangulation<2>::limit_level_difference_at_vertices,
    parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
  make_periodic_box(mesh, 0.8); // refines up to x = 0.25 and 1.75 only
  NavierStokesSolver<2, 2> solver(mesh, NavierStokesData());
  solver.set_periodic(0, 1, 0);
  REQUIRE_NOTHROW(solver.setup());

  parallel::distributed::Triangulation<2> lopsided(
    MPI_COMM_WORLD,
    Triangulation<2>::limit_level_difference_at_vertices,
    parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
  make_periodic_box(lopsided, 0.8);
  for (const auto &cell : lopsided.active_cell_iterators())
    if (cell->is_locally_owned() && cell->center()[0] < 0.2)
      cell->set_refine_flag();
  lopsided.execute_coarsening_and_refinement();
  NavierStokesSolver<2, 2> broken(lopsided, NavierStokesData());
  broken.set_periodic(0, 1, 0);
  REQUIRE_THROWS_WITH(broken.setup(),
                      Catch::Contains("different refinement levels") &&
                        Catch::Contains("periodic"));

  NavierStokesSolver<2, 2> unknown(mesh, NavierStokesData());
  unknown.set_free_slip(7);
  REQUIRE_THROWS_WITH(unknown.setup(),
                      Catch::Contains("boundary id") &&
                        Catch::Contains("0, 1, 2, 3"));
}


namespace
{
  /// The Taylor-Green vortex's box [0, 2]^2, periodic in x and y, 16^2
  /// cells; periodic() sets the flow's periodicity on it (before setup()).
  struct TaylorGreenBox
  {
    parallel::distributed::Triangulation<2> mesh;

    TaylorGreenBox()
      : mesh(MPI_COMM_WORLD,
             Triangulation<2>::limit_level_difference_at_vertices,
             parallel::distributed::Triangulation<
               2>::construct_multigrid_hierarchy)
    {
      GridGenerator::hyper_cube(mesh, 0, 2, true);
      make_periodic(mesh, {{0, 1, 0}, {2, 3, 1}});
      mesh.refine_global(4);
    }

    static void
    periodic(NavierStokesSolver<2, 2> &solver)
    {
      solver.set_periodic(0, 1, 0);
      solver.set_periodic(2, 3, 1);
    }
  };
} // namespace

TEST_CASE("BDF2 Navier-Stokes in a fully periodic box: the Taylor-Green "
          "vortex decays at the exact rate",
          "[flow][boundaries]")
{
  const double     rho = 1, nu = 0.05, T = 0.4, dt = 0.0125;
  TaylorGreenBox   box;
  auto            &mesh = box.mesh;
  NavierStokesData data;
  data.density   = rho;
  data.viscosity = rho * nu;
  NavierStokesSolver<2, 2> solver(mesh, data);
  TaylorGreenBox::periodic(solver);
  solver.setup();
  solver.set_initial_velocity(TaylorGreen(nu), 0);
  const unsigned int steps = std::lround(T / dt);
  for (unsigned int s = 0; s < steps; ++s)
    solver.advance(dt);
  TaylorGreen exact(nu);
  exact.set_time(T);
  const double error = l2_error(solver,
                                solver.velocity_dof_handler(),
                                solver.solution().block(0),
                                exact,
                                mesh);
  // ||u(T)||_L2 over [0, 2]^2: int |u|^2 = 2 F^2
  const double         F     = std::exp(-2 * M_PI * M_PI * nu * T);
  const double         norm  = std::sqrt(2.) * F;
  const FlowStatistics stats = solver.statistics();
  INFO("relative L2 error " << error / norm << ", kinetic energy "
                            << stats.kinetic_energy << " vs " << rho * F * F
                            << ", divergence " << stats.divergence_l2);
  // measured 9.7e-4 (1 and 2 ranks): BDF2 at dt = T/32 on 16^2 cells
  CHECK(error < 2e-3 * norm);
  // E = 1/2 rho int |u|^2 = 1/2 rho 2 F^2 = rho F^2 over [0, 2]^2
  CHECK(std::abs(stats.kinetic_energy - rho * F * F) < 2e-3 * rho * F * F);
  // the energy's loss rate: int 2 mu eps : eps = mu int |grad u|^2 (the
  // field is periodic and solenoidal) = 4 pi^2 mu F^2 = -dE/dt
  const double dissipation = 4 * M_PI * M_PI * rho * nu * F * F;
  INFO("viscous dissipation " << stats.viscous_dissipation << " vs "
                              << dissipation);
  CHECK(std::abs(stats.viscous_dissipation - dissipation) < 2e-3 * dissipation);
}

namespace
{
  /// rho = 1, mu = nu and the force per volume f = c u_TG(x) + (0, -g) of a
  /// material field (what a level set's surface tension and gravity are).
  class ForcedMaterial : public MaterialField<2>
  {
  public:
    ForcedMaterial(const double nu, const double c, const double g)
      : nu(nu)
      , c(c)
      , g(g)
    {
    }
    void
    reinit(const Quadrature<2> &) override
    {
    }
    void
    values(const Triangulation<2>::cell_iterator &,
           const bool,
           const std::vector<Point<2>> &x,
           std::vector<double>         &rho,
           std::vector<double>         &mu) const override
    {
      rho.assign(x.size(), 1.);
      mu.assign(x.size(), nu);
    }
    bool
    has_force() const override
    {
      return true;
    }
    void
    force(const Triangulation<2>::cell_iterator &,
          const std::vector<Point<2>> &x,
          const std::vector<Tensor<2, 2>> &,
          std::vector<Tensor<1, 2>> &f) const override
    {
      const TaylorGreen u(nu);
      f.resize(x.size());
      for (unsigned int q = 0; q < x.size(); ++q)
        f[q] = Tensor<1, 2>({c * u.value(x[q], 0), c * u.value(x[q], 1) - g});
    }

  private:
    const double nu, c, g;
  };
} // namespace

TEST_CASE("Force power: int f . u of a material field's force on the "
          "Taylor-Green vortex",
          "[flow][boundaries]")
{
  // f = c u_TG + (0, -g) on [0, 2]^2: int f . u = c int |u|^2 = 2 c (the
  // vortex's mean vertical velocity is zero, so gravity does no work)
  const double     nu = 0.05, c = 3, g = 9.81;
  TaylorGreenBox   box;
  auto            &mesh = box.mesh;
  NavierStokesData data;
  data.viscosity = nu;
  NavierStokesSolver<2, 2> solver(mesh, data);
  solver.set_material_field(std::make_shared<ForcedMaterial>(nu, c, g));
  TaylorGreenBox::periodic(solver);
  solver.setup();
  solver.set_initial_velocity(TaylorGreen(nu), 0);
  const double power = solver.statistics().force_power;
  INFO("force power " << power << " vs " << 2 * c);
  // measured 5e-5 relative (the Q2 interpolant of u on 16^2 cells)
  CHECK(std::abs(power - 2 * c) < 1e-4 * 2 * c);
}

TEST_CASE("Mesh changes carry the whole BDF2 state: refining and coarsening "
          "back mid-run changes nothing",
          "[flow][boundaries]")
{
  // Taylor-Green with its exact Dirichlet data on [0, 1]^2: 6 steps
  // uninterrupted vs. 3 steps, refine x < 0.5, coarsen back, 3 steps. Q2/Q1
  // interpolation under refinement and the restriction back are exact, so
  // velocity, previous velocity, pressure, time and step history must all
  // survive for the results to agree to the solver tolerance.
  const double nu = 0.05, dt = 0.02;
  const auto   run = [&](const bool round_trip) {
    parallel::distributed::Triangulation<2> mesh(
      MPI_COMM_WORLD,
      Triangulation<2>::limit_level_difference_at_vertices,
      parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
    GridGenerator::hyper_cube(mesh, 0, 1);
    mesh.refine_global(3);
    NavierStokesData data;
    data.viscosity = nu;
    data.tolerance = 1e-12;
    NavierStokesSolver<2, 2> solver(mesh, data);
    solver.set_dirichlet(0, std::make_shared<TaylorGreen>(nu));
    solver.setup();
    solver.set_initial_velocity(TaylorGreen(nu), 0);
    for (unsigned int s = 0; s < 6; ++s)
      {
        if (round_trip && s == 3)
          {
            for (const auto &cell : mesh.active_cell_iterators())
              if (cell->is_locally_owned() && cell->center()[0] < 0.5)
                cell->set_refine_flag();
            solver.prepare_mesh_change();
            mesh.execute_coarsening_and_refinement();
            solver.finish_mesh_change();
            CHECK(mesh.n_global_active_cells() == 64 + 3 * 32);
            for (const auto &cell : mesh.active_cell_iterators())
              if (cell->is_locally_owned() && cell->level() == 4)
                cell->set_coarsen_flag();
            solver.prepare_mesh_change();
            mesh.execute_coarsening_and_refinement();
            solver.finish_mesh_change();
            CHECK(mesh.n_global_active_cells() == 64);
          }
        solver.advance(dt);
      }
    CHECK(std::abs(solver.time() - 6 * dt) < 1e-14);
    return std::make_pair(solver.statistics(),
                          solver.pressure_at(Point<2>(0.3, 0.7)));
  };
  const auto [plain, plain_p]     = run(false);
  const auto [changed, changed_p] = run(true);
  INFO("kinetic energy " << plain.kinetic_energy << " vs "
                         << changed.kinetic_energy << ", pressure " << plain_p
                         << " vs " << changed_p);
  CHECK(std::abs(changed.kinetic_energy - plain.kinetic_energy) <
        1e-9 * plain.kinetic_energy);
  CHECK(std::abs(changed_p - plain_p) < 1e-8 * std::abs(plain_p));
}

namespace
{
  /// Smoothed two-layer material, y > 1/2 heavy and viscous:
  /// a(y) = a_1 + (a_2 - a_1) H(y), H = (1 + tanh((y - 1/2)/w))/2.
  struct Layers
  {
    double rho_1 = 1, rho_2 = 1000, mu_1 = 0.01, mu_2 = 1, w = 0.05;
    double
    H(const double y) const
    {
      return 0.5 * (1 + std::tanh((y - 0.5) / w));
    }
    double
    dH(const double y) const
    {
      const double c = std::cosh((y - 0.5) / w);
      return 0.5 / (w * c * c);
    }
    double
    rho(const double y) const
    {
      return rho_1 + (rho_2 - rho_1) * H(y);
    }
    double
    mu(const double y) const
    {
      return mu_1 + (mu_2 - mu_1) * H(y);
    }
  };

  /// Forcing of the exact shear flow u = (sin(pi y) e^-t, 0), p = 0:
  /// f_x = rho dU/dt - d/dy(mu dU/dy).
  class LayeredForcing : public Function<2>
  {
  public:
    explicit LayeredForcing(const Layers &m)
      : Function<2>(2)
      , m(m)
    {
    }
    double
    value(const Point<2> &x, const unsigned int c) const override
    {
      if (c != 0)
        return 0;
      const double y = x[1], e = std::exp(-this->get_time());
      const double U  = std::sin(M_PI * y) * e,
                   dU = M_PI * std::cos(M_PI * y) * e, ddU = -M_PI * M_PI * U;
      return -m.rho(y) * U - ((m.mu_2 - m.mu_1) * m.dH(y) * dU + m.mu(y) * ddU);
    }

  private:
    const Layers m;
  };

  class LayeredExact : public Function<2>
  {
  public:
    LayeredExact()
      : Function<2>(2)
    {
    }
    double
    value(const Point<2> &x, const unsigned int c) const override
    {
      return c == 0 ? std::sin(M_PI * x[1]) * std::exp(-this->get_time()) : 0.;
    }
  };
} // namespace

TEST_CASE("Variable density (ratio 1000) and viscosity (ratio 100): a "
          "manufactured two-layer shear flow converges in time with BDF2",
          "[flow][boundaries]")
{
  const Layers        layers;
  const double        T = 0.5;
  std::vector<double> errors;
  double              energy_error = 0;
  for (const double dt : {0.02, 0.01})
    {
      parallel::distributed::Triangulation<2> mesh(
        MPI_COMM_WORLD,
        Triangulation<2>::limit_level_difference_at_vertices,
        parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
      GridGenerator::hyper_cube(mesh, 0, 1, true);
      make_periodic(mesh, {{0, 1, 0}});
      mesh.refine_global(5);
      NavierStokesData data;
      data.symmetric_gradient = true; // 2 mu eps(u): variable viscosity
      data.tolerance          = 1e-12;
      NavierStokesSolver<2, 2> solver(mesh, data);
      solver.set_material([&](const Point<2> &x) {
        return std::make_pair(layers.rho(x[1]), layers.mu(x[1]));
      });
      solver.set_periodic(0, 1, 0);
      solver.set_dirichlet(2, std::make_shared<Functions::ZeroFunction<2>>(2));
      solver.set_dirichlet(3, std::make_shared<Functions::ZeroFunction<2>>(2));
      solver.set_body_force(std::make_shared<LayeredForcing>(layers));
      solver.setup();
      solver.set_initial_velocity(LayeredExact(), 0);
      const unsigned int steps = std::lround(T / dt);
      for (unsigned int s = 0; s < steps; ++s)
        solver.advance(dt);
      LayeredExact exact;
      exact.set_time(T);
      const double error = l2_error(solver,
                                    solver.velocity_dof_handler(),
                                    solver.solution().block(0),
                                    exact,
                                    mesh);
      // ||u(T)|| = e^-T / sqrt(2) on the unit square
      errors.push_back(error / (std::exp(-T) / std::sqrt(2.)));
      // E = 1/2 int rho sin^2(pi y) e^-2T dx: by quadrature in y
      double    e_exact = 0;
      const int n       = 4000;
      for (int i = 0; i < n; ++i)
        {
          const double y = (i + 0.5) / n;
          e_exact += 0.5 * layers.rho(y) * std::pow(std::sin(M_PI * y), 2) / n;
        }
      e_exact *= std::exp(-2 * T);
      energy_error =
        std::abs(solver.statistics().kinetic_energy - e_exact) / e_exact;
    }
  const double order = std::log2(errors[0] / errors[1]);
  INFO("relative L2 errors " << errors[0] << ", " << errors[1] << " (order "
                             << order << "), kinetic energy error "
                             << energy_error);
  // measured (1 and 2 ranks): 4.0e-4, 1.0e-4, order 2.00; energy 2e-4
  CHECK(order > 1.7);
  CHECK(order < 2.4);
  CHECK(errors[1] < 1e-3);
  CHECK(energy_error < 1e-3);
}
