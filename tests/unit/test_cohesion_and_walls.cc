// Cohesion model and wall signed distance functions.
#include <meltdem/dem/contact_kernels.h>
#include <meltdem/dem/time_step.h>

#include "dem_test_helpers.h"
#include <catch2/catch.hpp>

using namespace MeltDEM;
using namespace MeltDEM::Testing;

TEST_CASE("Cohesion: pull-off force, van der Waals tail and cutoff",
          "[dem][cohesion]")
{
  MaterialPairData pair = pair_data(0.5, 0.3);
  pair.surface_energy   = 0.05; // J/m^2
  ContactModelData model;
  model.cohesion                 = true;
  model.hamaker_constant         = 4e-19;
  model.cohesion_cutoff_fraction = 0.01;
  const auto   properties        = single_material(1e8, 0.3, 4400, pair, model);
  const auto  &c                 = properties(0, 0);
  const double R_e               = 0.5e-3;
  const double F_po              = 4 * M_PI * 0.05 * R_e;
  const double g0                = std::sqrt(4e-19 * R_e / (6 * F_po));
  CHECK(relative_error(c.cohesion_inner_gap, g0) < 1e-12);
  CHECK(relative_error(c.cohesion_outer_gap, g0 / std::sqrt(0.01)) < 1e-12);
  CHECK(relative_error(cohesion_force(0, R_e, c), F_po) < 1e-12);
  CHECK(relative_error(cohesion_force(0.999999 * g0, R_e, c), F_po) < 1e-12);
  // continuous at g0, the tail A R_e / (6 g^2), c F_po at the cutoff
  CHECK(relative_error(cohesion_force(1.000001 * g0, R_e, c), F_po) < 1e-5);
  CHECK(relative_error(cohesion_force(3 * g0, R_e, c),
                       4e-19 * R_e / (6 * 9 * g0 * g0)) < 1e-12);
  CHECK(relative_error(cohesion_force(0.999999 * c.cohesion_outer_gap, R_e, c),
                       0.01 * F_po) < 1e-5);
  CHECK(cohesion_force(1.000001 * c.cohesion_outer_gap, R_e, c) == 0);
  CHECK(properties.max_interaction_gap() == c.cohesion_outer_gap);
}



TEST_CASE("Two cohesive spheres attract across a gap and rest at the overlap "
          "where Hertz balances the pull-off force",
          "[dem][cohesion]")
{
  const double     R = 0.5e-3, gamma = 0.05, E = 1e8, nu = 0.3;
  MaterialPairData pair = pair_data(0.3, 0.3);
  pair.surface_energy   = gamma;
  ContactModelData model;
  model.cohesion          = true;
  model.hamaker_constant  = 4e-19;
  const auto   properties = single_material(E, nu, 4400, pair, model);
  DEMSolver<3> solver(properties, DEMSolverSettings<3>());
  const double gap = 0.5 * properties(0, 0).cohesion_outer_gap;
  solver.particles().add(0, Point<3>(-R - 0.5 * gap, 0, 0), R, 4400, 0);
  solver.particles().add(1, Point<3>(R + 0.5 * gap, 0, 0), R, 4400, 0);
  const double dt =
    0.1 * rayleigh_time_step(solver.particles(), properties, MPI_COMM_SELF);
  solver.initialize();
  for (int step = 0; step < 200000; ++step)
    solver.step(dt);
  const auto  &p       = solver.particles();
  const double overlap = 2 * R - (p.position[1] - p.position[0]).norm();
  const double R_e = R / 2, F_po = 4 * M_PI * gamma * R_e;
  const double expected =
    std::pow(F_po /
               (4. / 3. * properties(0, 0).youngs_modulus * std::sqrt(R_e)),
             2. / 3.);
  INFO("overlap " << overlap << ", expected " << expected << ", speed "
                  << p.velocity[0].norm());
  CHECK(relative_error(overlap, expected) < 0.01);
  CHECK(p.velocity[0].norm() < 1e-6);
}



TEST_CASE("Wall signed distances and normals", "[dem][walls]")
{
  Tensor<1, 3> n;
  SECTION("box, particles inside and outside")
  {
    BoxWall<3> inside(Point<3>(0, 0, 0),
                      Point<3>(1, 2, 3),
                      WallSide::inside,
                      0);
    CHECK(inside.distance(Point<3>(0.5, 1, 0.2), n) == Approx(0.2));
    CHECK((n - Tensor<1, 3>({0, 0, 1})).norm() < 1e-14);
    CHECK(inside.distance(Point<3>(0.9, 1, 1.5), n) == Approx(0.1));
    CHECK((n - Tensor<1, 3>({-1, 0, 0})).norm() < 1e-14);
    BoxWall<3> outside(Point<3>(0, 0, 0),
                       Point<3>(1, 2, 3),
                       WallSide::outside,
                       0);
    CHECK(outside.distance(Point<3>(2, 3, 1), n) == Approx(std::sqrt(2.)));
    CHECK((n - Tensor<1, 3>({1, 1, 0}) / std::sqrt(2.)).norm() < 1e-14);
    CHECK(outside.distance(Point<3>(0.5, 1, 0.2), n) == Approx(-0.2));
  }
  SECTION("cylinder and sphere")
  {
    CylinderWall<3> drum(Point<3>(0, 0, 0),
                         Tensor<1, 3>({0, 0, 2}),
                         1.0,
                         WallSide::inside,
                         0);
    CHECK(drum.distance(Point<3>(0.6, 0, 5), n) == Approx(0.4));
    CHECK((n - Tensor<1, 3>({-1, 0, 0})).norm() < 1e-14);
    SphereWall<3> ball(Point<3>(1, 1, 1), 0.5, WallSide::outside, 0);
    CHECK(ball.distance(Point<3>(1, 1, 2), n) == Approx(0.5));
    CHECK((n - Tensor<1, 3>({0, 0, 1})).norm() < 1e-14);
    SphereWall<2> circle(Point<2>(0, 0), 2.0, WallSide::inside, 0);
    Tensor<1, 2>  n2;
    CHECK(circle.distance(Point<2>(0, 1.5), n2) == Approx(0.5));
    CHECK((n2 - Tensor<1, 2>({0, -1})).norm() < 1e-14);
  }
  SECTION("expression equals the plane it describes")
  {
    ExpressionWall<3> expression("(x + y) / sqrt(2)", 1e-6, 0);
    PlaneWall<3>      plane(Point<3>(), Tensor<1, 3>({1, 1, 0}), 0);
    Tensor<1, 3>      m;
    const Point<3>    x(0.3, -0.1, 4);
    CHECK(expression.distance(x, n) ==
          Approx(plane.distance(x, m)).epsilon(1e-12));
    CHECK((n - m).norm() < 1e-8);
  }
  SECTION("translation and rotation move the distance field")
  {
    const auto motion =
      WallMotion<3>::constant(Tensor<1, 3>({0, 0, 1}),
                              AngularVector<3>(
                                {0, M_PI / 2, 0}), // quarter turn per second
                              0,
                              1.0);
    PlaneWall<3> plane(Point<3>(), Tensor<1, 3>({0, 0, 1}), 0, motion);
    plane.set_time(2.0); // moved for 1 s: centre at z = 1, normal turned to +x
    CHECK(plane.distance(Point<3>(0.25, 0, 1), n) == Approx(0.25));
    CHECK((n - Tensor<1, 3>({1, 0, 0})).norm() < 1e-12);
    CHECK(plane.velocity_at(Point<3>(1, 0, 1)).norm() == 0); // motion over
    plane.set_time(0.5);
    const Tensor<1, 3> v = plane.velocity_at(Point<3>(1, 0, 0.5));
    // v + omega x (x - c): (0, 0, 1) + (0, pi/2, 0) x (1, 0, 0) = (0, 0, 1 -
    // pi/2)
    CHECK((v - Tensor<1, 3>({0, 0, 1 - M_PI / 2})).norm() < 1e-12);
  }
  SECTION("motion segments add their translations and compose rotations")
  {
    // a blade: along +x at 0.1 m/s for 1 s, rests, lifts at 0.5 m/s for
    // 0.2 s, then a quarter turn about z in 1 s
    WallMotion<3> motion;
    motion.segments = {{0, 1, Tensor<1, 3>({0.1, 0, 0}), {}},
                       {2, 2.2, Tensor<1, 3>({0, 0, 0.5}), {}},
                       {3, 4, {}, AngularVector<3>({0, 0, M_PI / 2})}};
    CHECK(motion.max_speed(2.) == Approx(M_PI));
    PlaneWall<3> plane(Point<3>(), Tensor<1, 3>({1, 0, 0}), 0, motion);
    plane.set_time(0.5);
    CHECK(plane.distance(Point<3>(0.3, 0, 0), n) == Approx(0.25));
    CHECK((plane.velocity_at(Point<3>()) - Tensor<1, 3>({0.1, 0, 0})).norm() <
          1e-15);
    plane.set_time(1.5); // at rest between segments: x = 0.1
    CHECK(plane.distance(Point<3>(0.3, 0, 0), n) == Approx(0.2));
    CHECK(plane.velocity_at(Point<3>()).norm() == 0);
    plane.set_time(2.1);
    CHECK(plane.velocity_at(Point<3>())[2] == Approx(0.5));
    CHECK(plane.current_center()[2] == Approx(0.05));
    plane.set_time(10); // turned by pi/2 about z through (0.1, 0, 0.1)
    CHECK(plane.current_center()[0] == Approx(0.1));
    CHECK(plane.current_center()[2] == Approx(0.1));
    CHECK(plane.distance(Point<3>(0.1, 0.7, 0), n) == Approx(0.7));
    CHECK((n - Tensor<1, 3>({0, 1, 0})).norm() < 1e-12);
    CHECK(plane.travelled_distance() == Approx(0.2));
    CHECK(plane.turned_angle() == Approx(M_PI / 2));
  }
}



TEST_CASE("A moving wall pushes a particle to its own speed", "[dem][walls]")
{
  // a piston (plane wall moving along its normal) and a free particle
  const auto properties = single_material(1e7, 0.3, 2500, pair_data(0.5, 0.3));
  DEMSolver<3> solver(properties, DEMSolverSettings<3>());
  const double R = 1e-3, V = 0.2;
  const auto   motion = WallMotion<3>::constant(Tensor<1, 3>({V, 0, 0}));
  solver.add_wall(std::make_unique<PlaneWall<3>>(Point<3>(),
                                                 Tensor<1, 3>({1, 0, 0}),
                                                 0,
                                                 motion));
  solver.particles().add(0, Point<3>(3 * R, 0, 0), R, 2500, 0);
  const double dt =
    0.1 * rayleigh_time_step(solver.particles(), properties, MPI_COMM_SELF);
  solver.initialize();
  while (solver.time() < 0.05)
    solver.step(dt);
  // the particle was hit at V, rebounded at (1 + e) V, and moves away faster
  // than the wall
  CHECK(relative_error(solver.particles().velocity[0][0], 1.5 * V) < 0.01);
  CHECK(solver.wall_forces()[0].norm() == 0);
}



namespace
{
  /// A constant load on every particle: the outside-model interface.
  class ConstantLoad : public ParticleLoadSource<3>
  {
  public:
    ConstantLoad(const Tensor<1, 3> &force, const AngularVector<3> &torque)
      : load{force, torque}
    {
    }
    void
    add_loads(const ParticleStore<3> &,
              const double,
              std::vector<RigidBodyLoad<3>> &loads) override
    {
      for (auto &l : loads)
        {
          l.force += load.force;
          l.torque += load.torque;
        }
    }

  private:
    RigidBodyLoad<3> load;
  };
} // namespace



TEST_CASE("Loads of an outside model enter the same step as gravity",
          "[dem][loads]")
{
  const auto properties = single_material(1e7, 0.3, 2500, pair_data(0.5));
  DEMSolverSettings<3> settings;
  settings.gravity[2] = -9.81;
  DEMSolver<3> solver(properties, settings);
  solver.particles().add(0, Point<3>(), 1e-3, 2500, 0);
  const double m = solver.particles().mass(0),
               I = solver.particles().moment_of_inertia(0);
  // cancels gravity and spins the particle up at 1000 rad/s^2 about x
  ConstantLoad load(Tensor<1, 3>({0, 0, 9.81 * m}),
                    AngularVector<3>({1000 * I, 0, 0}));
  solver.add_load_source(load);
  solver.initialize();
  for (int step = 0; step < 1000; ++step)
    solver.step(1e-5);
  const auto &p = solver.particles();
  CHECK(p.velocity[0].norm() < 1e-15);
  CHECK(Tensor<1, 3>(p.position[0]).norm() < 1e-15);
  // no lag: omega = alpha t exactly (velocity Verlet integrates a constant
  // load without error)
  CHECK(relative_error(p.angular_velocity[0][0], 1000 * 1e-2) < 1e-12);
}
