// Normal impacts against the analytic Hertz solution and the input
// restitution (doc/verification.md, section "Normal impact").
#include <meltdem/dem/time_step.h>

#include <catch2/catch.hpp>

#include "dem_test_helpers.h"

using namespace MeltDEM;
using namespace MeltDEM::Testing;

namespace
{
  struct ImpactResult
  {
    double max_force   = 0;
    double max_overlap = 0;
    double duration    = 0;
    double restitution = 0;
  };

  /// Head-on impact of particle 0 (radius r0) on particle 1 (radius r1) or,
  /// if r1 == 0, on a plane wall, at relative normal speed v, no gravity.
  template <int dim>
  ImpactResult
  run_impact(const ContactProperties &properties,
             const double             r0,
             const double             r1,
             const double             v,
             const double             steps_per_contact)
  {
    DEMSolverSettings<dim> settings;
    DEMSolver<dim>         solver(properties, settings);
    Point<dim>             x0, x1;
    Tensor<1, dim>         v0, v1;
    const double           gap = 1e-3 * r0;
    x0[0]                      = -r0 - gap;
    if (r1 > 0)
      {
        x1[0] = r1 + gap;
        v0[0] = 0.5 * v;
        v1[0] = -0.5 * v;
        solver.particles().add(0, x0, r0, properties.material(0).density, 0, v0);
        solver.particles().add(1, x1, r1, properties.material(0).density, 0, v1);
      }
    else
      {
        x0[0] = -r0 - gap;
        v0[0] = v;
        solver.particles().add(0, x0, r0, properties.material(0).density, 0, v0);
        Tensor<1, dim> n;
        n[0] = -1;
        solver.add_wall(std::make_unique<PlaneWall<dim>>(Point<dim>(), n, 0));
      }
    const double t_c =
      hertz_contact_time(solver.particles(), properties, solver.walls(), v);
    const double dt = t_c / steps_per_contact;
    solver.initialize();

    const auto overlap = [&]() {
      const auto &p = solver.particles();
      const int   a = p.find(0);
      if (r1 > 0)
        {
          const int b = p.find(1);
          return p.radius[a] + p.radius[b] - (p.position[b] - p.position[a]).norm();
        }
      return p.radius[a] + p.position[a][0];
    };
    const auto approach_speed = [&]() {
      const auto &p = solver.particles();
      const int   a = p.find(0);
      return r1 > 0 ? p.velocity[a][0] - p.velocity[p.find(1)][0] : p.velocity[a][0];
    };
    ImpactResult result;
    double       t_start = -1, previous_overlap = overlap(), previous_time = 0;
    for (int step = 0; step < 100 * steps_per_contact + 1000; ++step)
      {
        solver.step(dt);
        const double delta = overlap();
        const auto & p     = solver.particles();
        result.max_force   = std::max(result.max_force, p.force[p.find(0)].norm());
        result.max_overlap = std::max(result.max_overlap, delta);
        if (t_start < 0 && delta > 0)
          t_start = previous_time + (solver.time() - previous_time) *
                                      (-previous_overlap) / (delta - previous_overlap);
        if (t_start >= 0 && delta <= 0 && previous_overlap > 0)
          result.duration = previous_time +
                            (solver.time() - previous_time) * previous_overlap /
                              (previous_overlap - delta) -
                            t_start;
        // done once separated and free of force (an attractive tail ends
        // with the overlap)
        if (result.duration > 0 && p.force[p.find(0)].norm() == 0)
          break;
        previous_overlap = delta;
        previous_time    = solver.time();
      }
    REQUIRE(result.duration > 0);
    result.restitution = -approach_speed() / v;
    return result;
  }
} // namespace



TEST_CASE("Elastic Hertz impact matches the analytic peak force, overlap and "
          "duration within 0.5%",
          "[dem][hertz]")
{
  const double E = 2e8, nu = 0.3, rho = 2500, R = 1e-3, v = 0.5;
  const auto   properties = single_material(E, nu, rho, pair_data(1.0));
  const double Y_e        = properties(0, 0).youngs_modulus;

  SECTION("sphere-sphere, 3D")
  {
    const double m   = 4. / 3. * M_PI * R * R * R * rho;
    const auto   ref = hertz_impact(m / 2, R / 2, Y_e, v);
    const auto   res = run_impact<3>(properties, R, R, v, 1000);
    CHECK(relative_error(res.max_force, ref.max_force) < 0.005);
    CHECK(relative_error(res.max_overlap, ref.max_overlap) < 0.005);
    CHECK(relative_error(res.duration, ref.duration) < 0.005);
    CHECK(relative_error(res.restitution, 1.0) < 1e-4);
  }
  SECTION("sphere-sphere of radii R and 3R, 3D")
  {
    const double m0  = 4. / 3. * M_PI * R * R * R * rho;
    const double m1  = 27 * m0;
    const auto   ref = hertz_impact(m0 * m1 / (m0 + m1), 0.75 * R, Y_e, v);
    const auto   res = run_impact<3>(properties, R, 3 * R, v, 1000);
    CHECK(relative_error(res.max_force, ref.max_force) < 0.005);
    CHECK(relative_error(res.max_overlap, ref.max_overlap) < 0.005);
    CHECK(relative_error(res.duration, ref.duration) < 0.005);
  }
  SECTION("sphere-plane, 3D")
  {
    const auto   wall_properties = single_material(E, nu, rho, pair_data(1.0));
    const double m               = 4. / 3. * M_PI * R * R * R * rho;
    const auto   ref             = hertz_impact(m, R, Y_e, v);
    const auto   res             = run_impact<3>(wall_properties, R, 0, v, 1000);
    CHECK(relative_error(res.max_force, ref.max_force) < 0.005);
    CHECK(relative_error(res.max_overlap, ref.max_overlap) < 0.005);
    CHECK(relative_error(res.duration, ref.duration) < 0.005);
  }
  SECTION("disk-disk and disk-plane, 2D")
  {
    const double m   = M_PI * R * R * (2 * R) * rho; // disk, thickness 2R
    const auto   ref = hertz_impact(m / 2, R / 2, Y_e, v);
    const auto   res = run_impact<2>(properties, R, R, v, 1000);
    CHECK(relative_error(res.max_force, ref.max_force) < 0.005);
    CHECK(relative_error(res.max_overlap, ref.max_overlap) < 0.005);
    CHECK(relative_error(res.duration, ref.duration) < 0.005);
    const auto ref_wall = hertz_impact(m, R, Y_e, v);
    const auto res_wall = run_impact<2>(properties, R, 0, v, 1000);
    CHECK(relative_error(res_wall.max_force, ref_wall.max_force) < 0.005);
    CHECK(relative_error(res_wall.duration, ref_wall.duration) < 0.005);
  }
}



TEST_CASE("Measured restitution equals the input within 1% for both normal "
          "force models",
          "[dem][restitution]")
{
  const double R = 1e-3, v = 1.0;
  for (const auto model :
       {NormalForceModel::hertz, NormalForceModel::hertz_non_attractive})
    for (const double e : {0.1, 0.3, 0.5, 0.7, 0.9, 1.0})
      {
        const auto properties =
          single_material(1e7, 0.3, 2500, pair_data(e), model_data(model));
        const auto pair = run_impact<3>(properties, R, R, v, 200);
        const auto wall = run_impact<3>(properties, R, 0, v, 200);
        INFO("model " << DEM::to_string(model) << ", e = " << e << ": pair "
                      << pair.restitution << ", wall " << wall.restitution);
        CHECK(relative_error(pair.restitution, e) < 0.01);
        CHECK(relative_error(wall.restitution, e) < 0.01);
      }
}



TEST_CASE("Restitution does not depend on the impact speed", "[dem][restitution]")
{
  const auto properties = single_material(
    1e7, 0.3, 2500, pair_data(0.5), model_data(NormalForceModel::hertz_non_attractive));
  for (const double v : {0.01, 1.0, 10.0})
    {
      const auto result = run_impact<3>(properties, 1e-3, 1e-3, v, 200);
      INFO("v = " << v << ": e = " << result.restitution);
      CHECK(relative_error(result.restitution, 0.5) < 0.01);
    }
}



TEST_CASE("Impact ODE: the non-attractive calibration is exact, the clipped "
          "force without it is not",
          "[dem][restitution]")
{
  for (const double e : {0.05, 0.3, 0.9, 0.99})
    {
      const double c = normal_damping_for_restitution(e, NormalForceModel::hertz_non_attractive);
      CHECK(std::abs(impact_restitution(c, NormalForceModel::hertz_non_attractive) - e) < 1e-6);
      // the same dashpot in the attractive model differs (too low e)
      const double c_signed = normal_damping_for_restitution(e, NormalForceModel::hertz);
      CHECK(std::abs(impact_restitution(c_signed, NormalForceModel::hertz) - e) < 1e-4);
    }
  // Clipping the Tsuji dashpot without recalibration gives e too high
  // (contact_model.md: input 0.1 measures 0.25).
  const double c01 = normal_damping_for_restitution(0.1, NormalForceModel::hertz);
  CHECK(impact_restitution(c01, NormalForceModel::hertz_non_attractive) == Approx(0.25).epsilon(0.02));
}
