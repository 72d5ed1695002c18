#include <meltdem/coupling/repulsion_loads.h>
#include <meltdem/dem/particle_store.h>
#include <meltdem/dem/wall.h>

#include <deal.II/base/numbers.h>

#include <cmath>

#include <catch2/catch.hpp>

using namespace MeltDEM;
using namespace dealii;

namespace
{
  // disks of the drafting-kissing-tumbling case: d = 2.5 mm, 2.5 mm thick,
  // density 1500 kg/m^3 in a fluid of 1000 kg/m^3 under g = 9.81 m/s^2
  constexpr double R = 1.25e-3, thickness = 2.5e-3, rho = 1500, rho_f = 1000;
  constexpr double g = 9.81, zeta = 3e-4, K = 100;

  double
  disk_buoyant_weight()
  {
    return (rho - rho_f) * numbers::PI * R * R * thickness * g;
  }

  /// The repulsion between such disks, without walls, over the range zeta.
  struct DiskRepulsion
  {
    std::vector<std::unique_ptr<DEM::Wall<2>>> no_walls;
    Coupling::RepulsionLoads<2>                loads{no_walls,
                                      K,
                                      rho_f,
                                      Tensor<1, 2>({0, -g})};
    DiskRepulsion()
    {
      loads.set_range(zeta);
    }
  };
} // namespace

TEST_CASE("Repulsion between disks: F_0 ((zeta - h)/zeta)^2 along the line "
          "of centres, equal and opposite, constant in contact, none beyond "
          "the range",
          "[coupling]")
{
  DiskRepulsion                disks;
  Coupling::RepulsionLoads<2> &repulsion = disks.loads;
  const double                 F_0       = K * disk_buoyant_weight();
  // the force on disk 0 of a pair at the gap h along the direction e
  const auto on_first = [&](const double h, const Tensor<1, 2> &e) {
    DEM::ParticleStore<2> store(thickness);
    store.add(0, Point<2>(), R, rho, 0);
    store.add(1, Point<2>() + (2 * R + h) * e, R, rho, 0);
    std::vector<RigidBodyLoad<2>> loads(2);
    repulsion.add_loads(store, 0, loads);
    // equal and opposite
    CHECK((loads[0].force + loads[1].force).norm() <=
          1e-14 * (loads[0].force.norm() + 1e-30));
    return loads[0].force;
  };
  const Tensor<1, 2> e = Tensor<1, 2>({3, 4}) / 5.;
  CHECK(repulsion.buoyant_weight(
          [] {
            DEM::ParticleStore<2> s(thickness);
            s.add(0, Point<2>(), R, rho, 0);
            return s;
          }(),
          0) == Approx(disk_buoyant_weight()).epsilon(1e-12));
  // pushed away from the partner, along -e
  CHECK((on_first(0.25 * zeta, e) + F_0 * 0.75 * 0.75 * e).norm() <=
        1e-12 * F_0);
  CHECK((on_first(0.9 * zeta, e) + F_0 * 0.01 * e).norm() <= 1e-12 * F_0);
  CHECK((on_first(-1e-5, e) + F_0 * e).norm() <= 1e-12 * F_0);
  CHECK(on_first(1.01 * zeta, e).norm() == 0);
  // the step the DEM must take: dt sqrt(2 F_0 / zeta / (m / 2))
  DEM::ParticleStore<2> one(thickness);
  one.add(0, Point<2>(), R, rho, 0);
  const double m = rho * numbers::PI * R * R * thickness;
  CHECK(repulsion.stiffness_number(one, 1e-5) ==
        Approx(1e-5 * std::sqrt(2 * F_0 / zeta / (0.5 * m))).epsilon(1e-12));
}

TEST_CASE("Repulsion from a wall acts along the wall's normal with the "
          "particle's own buoyant weight",
          "[coupling]")
{
  std::vector<std::unique_ptr<DEM::Wall<3>>> walls;
  walls.push_back(std::make_unique<DEM::PlaneWall<3>>(Point<3>(),
                                                      Tensor<1, 3>({0, 0, 1}),
                                                      0));
  // a sphere lighter than the fluid is pushed away all the same
  const double                rho_light = 400;
  Coupling::RepulsionLoads<3> repulsion(walls,
                                        K,
                                        rho_f,
                                        Tensor<1, 3>({0, 0, -g}));
  repulsion.set_range(zeta);
  DEM::ParticleStore<3> store;
  store.add(0, Point<3>(1e-3, 0, R + 0.5 * zeta), R, rho_light, 0);
  std::vector<RigidBodyLoad<3>> loads(1);
  repulsion.add_loads(store, 0, loads);
  const double W = (rho_f - rho_light) * 4. / 3. * numbers::PI * R * R * R * g;
  CHECK(loads[0].force[2] == Approx(K * W * 0.25).epsilon(1e-12));
  CHECK(std::abs(loads[0].force[0]) + std::abs(loads[0].force[1]) == 0);
}

TEST_CASE("Repulsion is conservative: a head-on pair below the barrier turns "
          "at the gap where the work equals the kinetic energy and leaves "
          "with its approach speed",
          "[coupling]")
{
  DiskRepulsion                disks;
  Coupling::RepulsionLoads<2> &repulsion = disks.loads;
  DEM::ParticleStore<2>        store(thickness);
  const double                 v = 0.05; // each towards the other [m/s]
  store.add(0, Point<2>(-R - 0.5 * zeta, 0), R, rho, 0, Tensor<1, 2>({v, 0}));
  store.add(1, Point<2>(R + 0.5 * zeta, 0), R, rho, 0, Tensor<1, 2>({-v, 0}));
  const double m   = rho * numbers::PI * R * R * thickness;
  const double F_0 = K * disk_buoyant_weight();
  // the work F_0 zeta / 3 (1 - h/zeta)^3 from the range to the gap h
  // equals the relative kinetic energy m_e (2 v)^2 / 2, m_e = m / 2
  const double energy = 0.25 * m * 4 * v * v;
  REQUIRE(energy < F_0 * zeta / 3);
  const double h_turn = zeta * (1 - std::cbrt(3 * energy / (F_0 * zeta)));
  // velocity Verlet at a step well inside the stability limit
  const double dt           = 0.02 / std::sqrt(2 * F_0 / zeta / (0.5 * m));
  double       smallest_gap = zeta;
  const auto   force        = [&]() {
    std::vector<RigidBodyLoad<2>> loads(2);
    repulsion.add_loads(store, 0, loads);
    return loads;
  };
  auto loads = force();
  for (unsigned int step = 0; step < 100000; ++step)
    {
      for (unsigned int i = 0; i < 2; ++i)
        {
          store.velocity[i] += 0.5 * dt / m * loads[i].force;
          store.position[i] += dt * store.velocity[i];
        }
      loads = force();
      for (unsigned int i = 0; i < 2; ++i)
        store.velocity[i] += 0.5 * dt / m * loads[i].force;
      const double gap = store.position[1][0] - store.position[0][0] - 2 * R;
      smallest_gap     = std::min(smallest_gap, gap);
      if (gap > zeta)
        break;
    }
  CHECK(smallest_gap == Approx(h_turn).epsilon(1e-3));
  CHECK(store.velocity[0][0] == Approx(-v).epsilon(1e-4));
  CHECK(store.velocity[1][0] == Approx(v).epsilon(1e-4));
}
