// Stiff and extreme cases: each runs stable (finite, bounded overlap) or
// stops with a message that says what to change.
#include <meltdem/core/exceptions.h>
#include <meltdem/dem/time_step.h>

#include "dem_test_helpers.h"
#include <catch2/catch.hpp>

using namespace MeltDEM;
using namespace MeltDEM::Testing;

namespace
{
  struct Outcome
  {
    double restitution       = 0;
    double max_overlap_ratio = 0;
    bool   finite            = true;
  };

  /// Particle 0 (radius r0) hits particle 1 (radius r1, at rest) or a plane
  /// (r1 = 0) at speed v, with the automatic time step of the scene.
  Outcome
  impact(const ContactProperties &properties,
         const double             r0,
         const double             r1,
         const double             v)
  {
    DEMSolver<3> solver(properties, DEMSolverSettings<3>());
    solver.particles().add(0,
                           Point<3>(-r0 * 1.01, 0, 0),
                           r0,
                           properties.material(0).density,
                           0,
                           Tensor<1, 3>({v, 0, 0}));
    if (r1 > 0)
      solver.particles().add(1,
                             Point<3>(r1 * 1.01, 0, 0),
                             r1,
                             properties.material(0).density,
                             0);
    else
      solver.add_wall(std::make_unique<PlaneWall<3>>(Point<3>(),
                                                     Tensor<1, 3>({-1, 0, 0}),
                                                     0));
    TimeStepData data;
    const auto   dt = choose_time_step<3>(data,
                                        solver.particles(),
                                        properties,
                                        solver.walls(),
                                        v,
                                        MPI_COMM_SELF)
                      .time_step;
    solver.initialize();
    Outcome out;
    bool    separated = false, touched = false;
    for (int step = 0; step < 2000000 && !separated; ++step)
      {
        solver.step(dt);
        const auto s = solver.statistics();
        touched      = touched || s.n_pair_contacts + s.n_wall_contacts > 0;
        out.max_overlap_ratio =
          std::max(out.max_overlap_ratio, s.max_overlap_ratio);
        const auto  &p = solver.particles();
        const double gap =
          r1 > 0 ?
            (p.position[p.find(1)] - p.position[p.find(0)]).norm() - r0 - r1 :
            -p.position[p.find(0)][0] - r0;
        separated = touched && gap > 0.01 * r0 &&
                    s.n_pair_contacts + s.n_wall_contacts == 0;
      }
    const auto &p = solver.particles();
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      out.finite = out.finite && std::isfinite(p.velocity[i].norm()) &&
                   std::isfinite(Tensor<1, 3>(p.position[i]).norm());
    const double v_rel = r1 > 0 ?
                           p.velocity[p.find(1)][0] - p.velocity[p.find(0)][0] :
                           -p.velocity[p.find(0)][0];
    out.restitution    = v_rel / v;
    return out;
  }
} // namespace



TEST_CASE("Steel, E = 200 GPa, R = 10 um: stable with the automatic time step",
          "[dem][extreme]")
{
  const auto properties =
    single_material(200e9,
                    0.3,
                    7800,
                    pair_data(0.5, 0.3),
                    model_data(NormalForceModel::hertz_non_attractive));
  const auto out = impact(properties, 10e-6, 10e-6, 1.0);
  CHECK(out.finite);
  CHECK(relative_error(out.restitution, 0.5) < 0.02);
  CHECK(out.max_overlap_ratio < 0.01);
}



TEST_CASE("Restitution e = 0.01 and e = 1 are stable and exact",
          "[dem][extreme]")
{
  for (const auto model :
       {NormalForceModel::hertz, NormalForceModel::hertz_non_attractive})
    for (const double e : {0.01, 1.0})
      {
        const auto properties =
          single_material(1e7, 0.3, 2500, pair_data(e, 0.3), model_data(model));
        const auto out = impact(properties, 1e-3, 1e-3, 1.0);
        INFO(DEM::to_string(model)
             << ", e = " << e << ": measured " << out.restitution);
        CHECK(out.finite);
        // with the automatic time step (t_c/100) the scheme error is < 1%
        // of e = 1 and < 0.002 absolute at e = 0.01
        CHECK(std::abs(out.restitution - e) < std::max(0.01 * e, 0.002));
      }
}



TEST_CASE(
  "Impact at 100 m/s: stable on stiff spheres, a clear stop on soft ones",
  "[dem][extreme]")
{
  const auto steel = single_material(200e9, 0.3, 7800, pair_data(0.5, 0.3));
  const auto out   = impact(steel, 1e-3, 1e-3, 100.0);
  CHECK(out.finite);
  CHECK(relative_error(out.restitution, 0.5) < 0.02);
  CHECK(out.max_overlap_ratio < 0.2);
  // a soft powder model (E = 1 MPa) cannot hold a 100 m/s impact
  const auto soft = single_material(1e6, 0.3, 2500, pair_data(0.5, 0.3));
  CHECK_THROWS_WITH(impact(soft, 1e-3, 1e-3, 100.0),
                    Catch::Contains("overlap limit") &&
                      Catch::Contains("raise Young's modulus"));
}



TEST_CASE("Size ratio 1:10 impact is stable and keeps its restitution",
          "[dem][extreme]")
{
  const auto properties = single_material(1e8, 0.3, 2500, pair_data(0.7, 0.3));
  const auto small_on_big = impact(properties, 0.1e-3, 1e-3, 1.0);
  CHECK(small_on_big.finite);
  CHECK(relative_error(small_on_big.restitution, 0.7) < 0.01);
}



TEST_CASE("Coincident centres and a centre on a wall stop with a message",
          "[dem][extreme]")
{
  const auto properties = single_material(1e7, 0.3, 2500, pair_data(0.5, 0.3));
  {
    DEMSolver<3> solver(properties, DEMSolverSettings<3>());
    solver.particles().add(0, Point<3>(0, 0, 0), 1e-3, 2500, 0);
    solver.particles().add(1, Point<3>(0, 0, 0), 1e-3, 2500, 0);
    CHECK_THROWS_AS(solver.initialize(), SimulationError);
    CHECK_THROWS_WITH(solver.initialize(),
                      Catch::Contains("coincident centres"));
  }
  {
    DEMSolver<3> solver(properties, DEMSolverSettings<3>());
    solver.particles().add(0, Point<3>(0, 0, 0), 1e-3, 2500, 0);
    solver.add_wall(
      std::make_unique<PlaneWall<3>>(Point<3>(), Tensor<1, 3>({0, 0, 1}), 0));
    CHECK_THROWS_WITH(solver.initialize(),
                      Catch::Contains("100% of the smaller radius"));
  }
}
