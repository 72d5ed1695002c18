// Normal impacts against the analytic Hertz solution and the input
// restitution (doc/verification.md, section "Normal impact").
#include <meltdem/dem/binary_impact.h>
#include <meltdem/dem/time_step.h>

#include "dem_test_helpers.h"
#include <catch2/catch.hpp>

using namespace MeltDEM;
using namespace MeltDEM::Testing;

namespace
{
  /// Impact with the time step t_c / steps_per_contact.
  template <int dim>
  BinaryImpact
  run_impact(const ContactProperties &properties,
             const double             r0,
             const double             r1,
             const double             v,
             const double             steps_per_contact)
  {
    ParticleStore<dim> store;
    store.add(0, Point<dim>(), r0, properties.material(0).density, 0);
    if (r1 > 0)
      store.add(1, Point<dim>(), r1, properties.material(0).density, 0);
    std::vector<std::unique_ptr<Wall<dim>>> walls;
    if (r1 == 0)
      walls.push_back(std::make_unique<PlaneWall<dim>>(
        Point<dim>(),
        Tensor<1, dim>(Point<dim>::unit_vector(0)),
        0));
    const double t_c =
      hertz_contact_time(store, properties, walls, v, MPI_COMM_SELF);
    return measure_binary_impact<dim>(properties,
                                      r0,
                                      r1,
                                      v,
                                      t_c / steps_per_contact);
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
    const auto   res = run_impact<3>(wall_properties, R, 0, v, 1000);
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



TEST_CASE("Restitution does not depend on the impact speed",
          "[dem][restitution]")
{
  const auto properties =
    single_material(1e7,
                    0.3,
                    2500,
                    pair_data(0.5),
                    model_data(NormalForceModel::hertz_non_attractive));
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
      const double c =
        normal_damping_for_restitution(e,
                                       NormalForceModel::hertz_non_attractive);
      CHECK(
        std::abs(impact_restitution(c, NormalForceModel::hertz_non_attractive) -
                 e) < 1e-6);
      // the same dashpot in the attractive model differs (too low e)
      const double c_signed =
        normal_damping_for_restitution(e, NormalForceModel::hertz);
      CHECK(std::abs(impact_restitution(c_signed, NormalForceModel::hertz) -
                     e) < 1e-4);
    }
  // Clipping the Tsuji dashpot without recalibration gives e too high
  // (contact_model.md: input 0.1 measures 0.25).
  const double c01 =
    normal_damping_for_restitution(0.1, NormalForceModel::hertz);
  CHECK(impact_restitution(c01, NormalForceModel::hertz_non_attractive) ==
        Approx(0.25).epsilon(0.02));
}
