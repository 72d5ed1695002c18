// Tangential force, torques and rolling resistance against rigid-body
// mechanics (contact_model.md, doc/verification.md).
#include <meltdem/dem/time_step.h>

#include "dem_test_helpers.h"
#include <catch2/catch.hpp>

using namespace MeltDEM;
using namespace MeltDEM::Testing;

namespace
{
  constexpr double E = 1e8, nu = 0.3, rho = 2500, R = 1e-3, g = 9.81;
  // The torque of the tangential force has the lever l = R - delta/2 (the
  // contact point in the middle of the overlap): impacts use a stiff
  // material, delta/R < 0.5%, so that l = R within the tolerances.
  constexpr double E_stiff = 1e10;

  struct ObliqueResult
  {
    double tangential_ratio; ///< v_t' / v_t
    double spin;             ///< omega' [rad/s], positive = the rolling sense
    double angular_impulse_balance; ///< |I dw - R m dv_t| / (I |dw|)
  };

  /// A sphere hits the plane z = 0 at speed v, angle theta from the normal,
  /// no gravity.
  ObliqueResult
  oblique_impact(const double theta, const double e, const double mu)
  {
    const auto properties =
      single_material(E_stiff,
                      nu,
                      rho,
                      pair_data(e, mu),
                      model_data(NormalForceModel::hertz_non_attractive));
    DEMSolver<3> solver(properties, DEMSolverSettings<3>());
    const double v = 1.0;
    Tensor<1, 3> velocity;
    velocity[0] = v * std::sin(theta);
    velocity[2] = -v * std::cos(theta);
    solver.particles().add(0, Point<3>(0, 0, R * 1.0001), R, rho, 0, velocity);
    solver.add_wall(
      std::make_unique<PlaneWall<3>>(Point<3>(), Tensor<1, 3>({0, 0, 1}), 0));
    const double t_c = hertz_contact_time(solver.particles(),
                                          properties,
                                          solver.walls(),
                                          v,
                                          MPI_COMM_SELF);
    const double dt  = t_c / 400;
    solver.initialize();
    bool touched = false;
    for (int step = 0; step < 100000; ++step)
      {
        solver.step(dt);
        const auto &p = solver.particles();
        if (p.position[0][2] < R)
          touched = true;
        if (touched && p.position[0][2] > R * 1.0001)
          break;
      }
    REQUIRE(touched);
    const auto  &p = solver.particles();
    const double m = p.mass(0), I = p.moment_of_inertia(0);
    // rolling in +x on the floor means omega_y > 0
    const double spin = p.angular_velocity[0][1];
    const double dv_t = p.velocity[0][0] - velocity[0];
    return {p.velocity[0][0] / velocity[0],
            spin,
            std::abs(I * spin + R * m * dv_t) / std::abs(I * spin)};
  }

  /// A sphere resting on the plane z = 0 at its equilibrium overlap under
  /// gravity, moving along x with speed v0 and rolling (no slip).
  template <typename Properties>
  DEMSolver<3>
  rolling_sphere(const Properties &properties, const double v0)
  {
    DEMSolverSettings<3> settings;
    settings.gravity[2] = -g;
    DEMSolver<3> solver(properties, settings);
    const double m   = 4. / 3. * M_PI * R * R * R * rho;
    const double Y_e = properties(0, 0).youngs_modulus;
    const double overlap =
      std::pow(m * g / (4. / 3. * Y_e * std::sqrt(R)), 2. / 3.);
    const double     lever = R - 0.5 * overlap;
    AngularVector<3> omega;
    omega[1] = v0 / lever;
    solver.particles().add(0,
                           Point<3>(0, 0, R - overlap),
                           R,
                           rho,
                           0,
                           Tensor<1, 3>({v0, 0, 0}),
                           omega);
    solver.add_wall(
      std::make_unique<PlaneWall<3>>(Point<3>(), Tensor<1, 3>({0, 0, 1}), 0));
    return solver;
  }
} // namespace



TEST_CASE("Oblique impact above the sliding threshold: rebound velocity and "
          "spin of gross sliding",
          "[dem][tangential]")
{
  // sliding throughout when tan(theta) > 3.5 mu (1 + e)
  for (const double e : {0.5, 0.9})
    for (const double theta_deg : {45., 60.})
      {
        const double mu = 0.1, theta = theta_deg * M_PI / 180;
        REQUIRE(std::tan(theta) > 3.5 * mu * (1 + e));
        const auto   r     = oblique_impact(theta, e, mu);
        const double ratio = 1 - mu * (1 + e) / std::tan(theta);
        const double spin  = 2.5 * mu * (1 + e) * std::cos(theta) / R;
        INFO("e = " << e << ", theta = " << theta_deg
                    << ": v_t'/v_t = " << r.tangential_ratio << " (rigid body "
                    << ratio << "), spin " << r.spin << " (" << spin << ")");
        CHECK(relative_error(r.tangential_ratio, ratio) < 0.01);
        CHECK(relative_error(r.spin, spin) < 0.01);
        CHECK(r.angular_impulse_balance < 0.005);
      }
}



TEST_CASE("Oblique impact below the sliding threshold: the contact sticks "
          "and the sphere leaves close to rolling",
          "[dem][tangential]")
{
  // Rigid body: v_t' = 5/7 v_t and omega' = v_t'/R. The elastic tangential
  // spring lets the contact point oscillate (Maw et al. 1976), so the
  // sphere leaves with a residual slip; a strongly damped spring (e = 0.3)
  // keeps it small. Gross sliding would leave the slip
  // 1 - 3.5 mu (1 + e) / tan(theta) = 0.56 of v_t at 60 degrees.
  const double mu = 0.5, e = 0.3, theta = 10 * M_PI / 180;
  REQUIRE(std::tan(theta) < 3.5 * mu * (1 + e));
  const auto   r    = oblique_impact(theta, e, mu);
  const double slip = r.tangential_ratio - r.spin * R / std::sin(theta);
  INFO("v_t'/v_t = " << r.tangential_ratio << ", slip'/v_t = " << slip);
  CHECK(std::abs(r.tangential_ratio - 5. / 7.) < 0.05);
  CHECK(std::abs(slip) < 0.1);
  // the tangential impulse stays below the Coulomb bound: the contact stuck
  CHECK(1 - r.tangential_ratio < 0.95 * mu * (1 + e) / std::tan(theta));
  CHECK(r.angular_impulse_balance < 0.005);
}



TEST_CASE("A rolling sphere keeps zero slip and constant speed without "
          "rolling resistance",
          "[dem][rolling]")
{
  const auto properties = single_material(E, nu, rho, pair_data(0.5, 0.5));
  auto       solver     = rolling_sphere(properties, 0.1);
  solver.initialize();
  const double dt =
    0.1 * rayleigh_time_step(solver.particles(), properties, MPI_COMM_SELF);
  for (int step = 0; step < 20000; ++step)
    solver.step(dt);
  const auto  &p       = solver.particles();
  const double overlap = R - p.position[0][2];
  const double slip =
    p.velocity[0][0] - p.angular_velocity[0][1] * (R - 0.5 * overlap);
  CHECK(std::abs(slip) < 1e-9);
  CHECK(relative_error(p.velocity[0][0], 0.1) < 1e-6);
}



TEST_CASE("Rolling resistance decelerates a rolling sphere as the model says",
          "[dem][rolling]")
{
  const double v0 = 0.05;
  SECTION("viscous: omega decays at the rate 5 mu_r g / (7 R)")
  {
    const double mu_r = 2e-3; // [s]
    const auto   properties =
      single_material(E,
                      nu,
                      rho,
                      pair_data(0.5, 0.5, mu_r),
                      model_data(NormalForceModel::hertz,
                                 RollingResistanceModel::viscous));
    auto solver = rolling_sphere(properties, v0);
    solver.initialize();
    const double dt =
      0.1 * rayleigh_time_step(solver.particles(), properties, MPI_COMM_SELF);
    const double T = 0.05;
    while (solver.time() < T)
      solver.step(dt);
    const double expected =
      v0 * std::exp(-5 * mu_r * g / (7 * R) * solver.time());
    INFO("v(T) = " << solver.particles().velocity[0][0] << ", expected "
                   << expected);
    CHECK(relative_error(solver.particles().velocity[0][0], expected) < 0.01);
  }
  SECTION("constant torque: v decreases at 5/7 mu_r g and the sphere stops")
  {
    const double mu_r = 0.05;
    const auto   properties =
      single_material(E,
                      nu,
                      rho,
                      pair_data(0.5, 0.5, mu_r),
                      model_data(NormalForceModel::hertz,
                                 RollingResistanceModel::constant_torque));
    auto solver = rolling_sphere(properties, v0);
    solver.initialize();
    const double dt =
      0.1 * rayleigh_time_step(solver.particles(), properties, MPI_COMM_SELF);
    const double a      = 5. / 7. * mu_r * g;
    const double t_stop = v0 / a;
    while (solver.time() < 0.5 * t_stop)
      solver.step(dt);
    const double expected = v0 - a * solver.time();
    INFO("v(t_stop/2) = " << solver.particles().velocity[0][0] << ", expected "
                          << expected);
    CHECK(relative_error(solver.particles().velocity[0][0], expected) < 0.01);
    while (solver.time() < 1.5 * t_stop)
      solver.step(dt);
    // at rest, no creeping back
    CHECK(std::abs(solver.particles().velocity[0][0]) < 1e-3 * v0);
    CHECK(std::abs(solver.particles().angular_velocity[0][1]) * R < 1e-3 * v0);
  }
}



TEST_CASE("A sphere on an incline rolls or slides as friction decides",
          "[dem][incline]")
{
  const double alpha = 30 * M_PI / 180;
  for (const double mu : {0.5, 0.1})
    {
      const auto properties = single_material(E, nu, rho, pair_data(0.5, mu));
      DEMSolverSettings<3> settings;
      settings.gravity[2] = -g;
      DEMSolver<3> solver(properties, settings);
      // plane through the origin tilted about y; downslope direction s
      const Tensor<1, 3> n({-std::sin(alpha), 0, std::cos(alpha)});
      const Tensor<1, 3> s({std::cos(alpha), 0, std::sin(alpha)});
      const double       m = 4. / 3. * M_PI * R * R * R * rho;
      const double       overlap =
        std::pow(m * g * std::cos(alpha) /
                   (4. / 3. * properties(0, 0).youngs_modulus * std::sqrt(R)),
                 2. / 3.);
      solver.particles().add(0, Point<3>((R - overlap) * n), R, rho, 0);
      solver.add_wall(std::make_unique<PlaneWall<3>>(Point<3>(), n, 0));
      solver.initialize();
      const double dt =
        0.1 * rayleigh_time_step(solver.particles(), properties, MPI_COMM_SELF);
      const auto downslope_speed = [&]() {
        return -(solver.particles().velocity[0] * s);
      };
      while (solver.time() < 0.01)
        solver.step(dt);
      const double t1 = solver.time(), v1 = downslope_speed();
      while (solver.time() < 0.03)
        solver.step(dt);
      const double a        = (downslope_speed() - v1) / (solver.time() - t1);
      const bool   rolls    = std::tan(alpha) <= 3.5 * mu;
      const double expected = rolls ?
                                5. / 7. * g * std::sin(alpha) :
                                g * (std::sin(alpha) - mu * std::cos(alpha));
      INFO("mu = " << mu << (rolls ? " (rolls)" : " (slides)") << ": a = " << a
                   << ", expected " << expected);
      CHECK(relative_error(a, expected) < 0.01);
      // rolling: no slip; sliding: slip grows
      const auto &p = solver.particles();
      // rolling down the slope turns the sphere about -y
      const double spin = -p.angular_velocity[0][1];
      const double slip = downslope_speed() - spin * R;
      if (rolls)
        CHECK(std::abs(slip) < 0.01 * downslope_speed());
      else
        CHECK(slip > 0.3 * downslope_speed());
    }
}



TEST_CASE("A wall added during a run keeps the tangential histories of the "
          "contacts in progress",
          "[dem][tangential]")
{
  // two spheres in an oblique collision; a plane far from both (it never
  // touches them) is present from the start in one run and added in the
  // middle of the contact in the other: the runs must not differ
  const auto properties = single_material(E_stiff,
                                          nu,
                                          rho,
                                          pair_data(0.5, 0.5),
                                          model_data(NormalForceModel::hertz));
  const auto far_wall   = [] {
    return std::make_unique<PlaneWall<3>>(Point<3>(0, 0, -1),
                                          Tensor<1, 3>({0, 0, 1}),
                                          0);
  };
  const Tensor<1, 3> v({0.3, 0, -1}); // 17 degrees off the line of centres
  std::vector<Tensor<1, 3>> final_state[2];
  unsigned int              contact_steps = 0;
  for (const bool added_later : {false, true})
    {
      DEMSolver<3> solver(properties, DEMSolverSettings<3>());
      solver.particles().add(0, Point<3>(0, 0, 0), R, rho, 0);
      solver.particles().add(1, Point<3>(0, 0, 2.0001 * R), R, rho, 0, v);
      if (!added_later)
        solver.add_wall(far_wall());
      solver.initialize();
      const double dt = 1e-8;
      for (unsigned int step = 0; step < 3000; ++step)
        {
          if (added_later && step == 1000)
            {
              REQUIRE(solver.statistics().n_pair_contacts == 1);
              solver.add_wall(far_wall());
            }
          solver.step(dt);
          contact_steps += solver.statistics().n_pair_contacts > 0;
        }
      const auto &p = solver.particles();
      for (unsigned int i = 0; i < 2; ++i)
        {
          const int k = p.find(i);
          final_state[added_later].push_back(p.velocity[k]);
          final_state[added_later].push_back(p.angular_velocity[k]);
        }
    }
  REQUIRE(contact_steps > 2000); // the contact spans the addition
  for (unsigned int k = 0; k < final_state[0].size(); ++k)
    {
      INFO("state " << k << ": " << final_state[0][k] << " vs "
                    << final_state[1][k] << ", relative difference "
                    << (final_state[0][k] - final_state[1][k]).norm() /
                         final_state[0][k].norm());
      // not bitwise: the re-initialization evaluates the forces at t once
      // more with v(t) in the dashpots instead of the predicted velocity
      // (measured 2e-9 relative; without the histories kept: 10%)
      CHECK((final_state[0][k] - final_state[1][k]).norm() <=
            1e-7 * (final_state[0][k].norm() + 1e-30));
    }
}
