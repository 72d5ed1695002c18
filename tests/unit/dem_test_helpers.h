#ifndef meltdem_tests_dem_test_helpers_h
#define meltdem_tests_dem_test_helpers_h

#include <meltdem/dem/contact_properties.h>
#include <meltdem/dem/dem_solver.h>

#include <vector>

namespace MeltDEM::Testing
{
  using namespace MeltDEM::DEM;

  /// One material with one pair: the common case of the tests.
  inline ContactProperties
  single_material(const double           E,
                  const double           nu,
                  const double           rho,
                  const MaterialPairData pair  = MaterialPairData(),
                  const ContactModelData model = ContactModelData())
  {
    MaterialData m;
    m.youngs_modulus = E;
    m.poisson_ratio  = nu;
    m.density        = rho;
    return ContactProperties({m}, {{pair}}, model);
  }

  inline MaterialPairData
  pair_data(const double e, const double mu = 0, const double mu_r = 0)
  {
    MaterialPairData p;
    p.restitution      = e;
    p.sliding_friction = mu;
    p.rolling_friction = mu_r;
    return p;
  }

  inline ContactModelData
  model_data(const NormalForceModel       normal  = NormalForceModel::hertz,
             const RollingResistanceModel rolling = RollingResistanceModel::none)
  {
    ContactModelData m;
    m.normal_force       = normal;
    m.rolling_resistance = rolling;
    return m;
  }

  /// Relative error |a - b| / |b|.
  inline double
  relative_error(const double a, const double b)
  {
    return std::abs(a - b) / std::abs(b);
  }
} // namespace MeltDEM::Testing

#endif
