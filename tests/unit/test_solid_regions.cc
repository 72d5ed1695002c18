// Solids with a prescribed motion in the flow (Flow::SolidRegion, the DEM's
// walls in a coupled run): their mask is the smoothed Heaviside of their
// signed distance, the band inside the solid, and a slab moving along a
// periodic channel drives the two Couette flows of its gaps, also where it
// covers a no-slip face (the face then moves with it).
#include <meltdem/coupling/wall_solids.h>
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
using MeltDEM::Testing::make_periodic;

namespace
{
  /// The slab lower < y < upper moving at (U, 0): d = max(lower - y,
  /// y - upper), negative inside.
  class Slab : public SolidRegion<2>
  {
  public:
    Slab(const double lower, const double upper, const double U)
      : lower(lower)
      , upper(upper)
      , U(U)
    {
    }
    double
    signed_distance(const Point<2> &x) const override
    {
      return std::max(lower - x[1], x[1] - upper);
    }
    Tensor<1, 2>
    velocity(const Point<2> &) const override
    {
      return Tensor<1, 2>({U, 0.});
    }

  private:
    const double lower, upper, U;
  };

  /// The weight of u_x over the strip a < y < b.
  class StripWeight : public Function<2>
  {
  public:
    StripWeight(const double a, const double b)
      : Function<2>(2)
      , a(a)
      , b(b)
    {
    }
    double
    value(const Point<2> &x, const unsigned int c) const override
    {
      return c == 0 && x[1] > a && x[1] < b ? 1. : 0.;
    }

  private:
    const double a, b;
  };

  /// The unit box periodic in x, faces 2 and 3 at y = 0 and 1, refined
  /// @p refinements times.
  void
  make_channel(parallel::distributed::Triangulation<2> &mesh,
               const unsigned int                       refinements)
  {
    GridGenerator::hyper_cube(mesh, 0, 1, true);
    make_periodic(mesh, {{0, 1, 0}});
    mesh.refine_global(refinements);
  }

  /// The mean of u_x over the strip a < y < b of the unit box.
  double
  strip_mean(const NavierStokesSolver<2, 2>                &solver,
             const parallel::distributed::Triangulation<2> &mesh,
             const double                                   a,
             const double                                   b)
  {
    Vector<float>     cellwise(mesh.n_active_cells());
    const StripWeight weight(a, b);
    VectorTools::integrate_difference(solver.mapping(),
                                      solver.velocity_dof_handler(),
                                      solver.solution().block(0),
                                      Functions::ZeroFunction<2>(2),
                                      cellwise,
                                      QGauss<2>(4),
                                      VectorTools::mean,
                                      &weight);
    // the mean norm integrates reference - u_h
    return -VectorTools::compute_global_error(mesh,
                                              cellwise,
                                              VectorTools::mean) /
           (b - a);
  }
} // namespace

TEST_CASE("A solid's mask: the smoothed Heaviside of its signed distance, "
          "its velocity where it covers a point",
          "[flow]")
{
  const double   w = 0.1;
  const Slab     slab(0.5, 0.7, 2.);
  ObstacleSet<2> set;
  set.set_solids({&slab});
  RigidBodyState<2> disk;
  disk.centre = Point<2>(0.5, 0.2);
  disk.radius = 0.1;
  set.reinit({disk}, w);
  REQUIRE(!set.is_solid(0));
  REQUIRE(set.is_solid(1));
  std::vector<unsigned int> near;
  // a box far from both
  set.candidates(BoundingBox<2>({Point<2>(0.9, 0.95), Point<2>(1., 1.)}), near);
  CHECK(near.empty());
  // a box reaching into the slab only
  set.candidates(BoundingBox<2>({Point<2>(0.9, 0.45), Point<2>(1., 0.55)}),
                 near);
  REQUIRE(near == std::vector<unsigned int>{1});
  Tensor<1, 2> us;
  // outside, on the surface, in the band, beyond it
  CHECK(set.indicator(1, Point<2>(0.3, 0.45)) == 0.);
  CHECK(set.indicator(1, Point<2>(0.3, 0.5)) == 0.);
  CHECK(set.indicator(1, Point<2>(0.3, 0.5 + w / 2)) ==
        Approx(0.5).epsilon(1e-12));
  CHECK(set.indicator(1, Point<2>(0.3, 0.5 + w)) == 1.);
  CHECK(set.indicator(1, Point<2>(0.3, 0.6)) == 1.);
  // the same profile as an obstacle's: d = -w/4 below the slab's surface
  // and inside the disk's
  CHECK(set.indicator(1, Point<2>(0.3, 0.5 + w / 4)) ==
        Approx(set.indicator(0, Point<2>(0.5, 0.3 - w / 4))).epsilon(1e-12));
  CHECK(set.mask(Point<2>(0.3, 0.6), near, us) == 1.);
  CHECK(us[0] == 2.);
  CHECK(us[1] == 0.);
}

TEST_CASE(
  "A solid slab moving along a periodic channel drives a Couette "
  "flow in each gap, its no-slip point within 0.12 h of the DEM's surface",
  "[flow]")
{
  // box [0, 1]^2 periodic in x, no slip at rest at y = 0 and 1; the slab
  // 0.6 < y < 0.8 moves at U: below it u = U y / (0.6 + delta), above it
  // U (1 - y) / (0.2 + delta), delta the flow's surface inside the slab
  const double U = 1, mu = 1;
  for (const unsigned int refinements : {5u, 6u})
    {
      parallel::distributed::Triangulation<2> mesh(
        MPI_COMM_WORLD,
        Triangulation<2>::limit_level_difference_at_vertices,
        parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
      make_channel(mesh, refinements);
      NavierStokesData data;
      data.viscosity = mu;
      data.density   = 1;
      const double h = 1. / (1 << refinements);
      // the automatic rule's rho h^2 / mu / 4096 of a coupled run
      data.penalty = h * h / mu / 4096;
      NavierStokesSolver<2, 2> solver(mesh, data);
      solver.set_periodic(0, 1, 0);
      for (const types::boundary_id id : {2, 3})
        solver.set_dirichlet(id,
                             std::make_shared<Functions::ZeroFunction<2>>(2));
      const Slab slab(0.6, 0.8, U);
      solver.set_solids({&slab});
      solver.setup();
      solver.set_obstacles({});
      const SolverInfo info = solver.solve();
      // strips on cell faces, in the gaps
      const double low_1 = strip_mean(solver, mesh, 0, 0.25);
      const double low_2 = strip_mean(solver, mesh, 0.25, 0.5);
      const double high  = strip_mean(solver, mesh, 0.875, 1);
      const double in    = strip_mean(solver, mesh, 0.625 + h, 0.75);
      // the strips' mean heights 0.125, 0.375 and 1 - 0.0625
      const double delta_low  = U * 0.375 / low_2 - 0.6;
      const double delta_high = U * 0.0625 / high - 0.2;
      INFO(refinements << " refinements, h " << h << ": " << info.iterations
                       << " iterations; strip means " << low_1 << ", " << low_2
                       << ", " << high << ", in the slab " << in << "; delta "
                       << delta_low << " (below), " << delta_high
                       << " (above), in h: " << delta_low / h);
      // linear below the slab (Q2 holds it exactly; measured 2.4e-6 off at
      // h = 1/64, the penalty's and the solver's error)
      CHECK(low_2 / low_1 == Approx(3).epsilon(1e-5));
      // the penalty holds the slab's velocity inside it
      CHECK(in == Approx(U).epsilon(1e-3));
      // the stiff penalty pins the no-slip point within a small part of a
      // cell of the DEM's surface (the band, one cell wide inside, would
      // allow h/2), on either side depending on where the surface cuts the
      // cells: measured -0.006 h and -0.054 h at h = 1/32, -0.054 h and
      // +0.059 h at h = 1/64; the bound is twice the largest, so that the
      // profile's error falls at first order in h
      CHECK(std::abs(delta_low) < 0.12 * h);
      CHECK(std::abs(delta_high) < 0.12 * h);
    }
}

TEST_CASE("A solid along a no-slip face: the face moves with it "
          "(WallSolids::face_velocity), and the gap below gets a Couette "
          "flow",
          "[flow]")
{
  // the slab 0.95 < y < 1.2 covers the top face y = 1: u = U y / (0.95 +
  // delta) below it. With the face held at rest the discrete field bends
  // inside the slab's cells, and the gap's top moved at 0.105 U (measured)
  const double                            U = 1, mu = 1, h = 1. / 32;
  parallel::distributed::Triangulation<2> mesh(
    MPI_COMM_WORLD,
    Triangulation<2>::limit_level_difference_at_vertices,
    parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
  make_channel(mesh, 5);
  NavierStokesData data;
  data.viscosity = mu;
  data.penalty   = h * h / mu / 4096;
  NavierStokesSolver<2, 2> solver(mesh, data);
  solver.set_periodic(0, 1, 0);
  for (const types::boundary_id id : {2, 3})
    solver.set_dirichlet(id,
                         MeltDEM::Coupling::WallSolids<2>::face_velocity(
                           solver.obstacle_set(),
                           std::make_shared<Functions::ZeroFunction<2>>(2)));
  const Slab slab(0.95, 1.2, U);
  solver.set_solids({&slab});
  solver.setup();
  solver.solve();
  const double low_1 = strip_mean(solver, mesh, 0, 0.25);
  const double low_2 = strip_mean(solver, mesh, 0.25, 0.5);
  const double delta = U * 0.375 / low_2 - 0.95;
  INFO("strip means " << low_1 << ", " << low_2 << ": delta " << delta / h
                      << " h");
  CHECK(low_2 / low_1 == Approx(3).epsilon(1e-5));
  CHECK(std::abs(delta) < 0.12 * h);
}
