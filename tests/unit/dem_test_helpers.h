#ifndef meltdem_tests_dem_test_helpers_h
#  define meltdem_tests_dem_test_helpers_h

#  include <meltdem/dem/contact_properties.h>
#  include <meltdem/dem/dem_solver.h>

#  include <vector>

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
  model_data(
    const NormalForceModel       normal  = NormalForceModel::hertz,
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

#include <random>

namespace MeltDEM::Testing
{
  /**
   * Place @p n non-overlapping particles with radii uniform in [r_min, r_max]
   * at random in the box [0, L]^dim (rejection sampling, O(n^2): for tests),
   * with random velocities of magnitude up to @p speed and random spins.
   */
  template <int dim>
  void
  add_random_particles(ParticleStore<dim> &store,
                       const unsigned int  n,
                       const double        r_min,
                       const double        r_max,
                       const double        L,
                       const double        speed,
                       const double        density,
                       const unsigned int  seed = 1)
  {
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> u(0., 1.);
    std::vector<Point<dim>>                x;
    std::vector<double>                    r;
    for (unsigned int attempt = 0; x.size() < n && attempt < 1000000; ++attempt)
      {
        const double radius = r_min + (r_max - r_min) * u(rng);
        Point<dim>   p;
        for (int d = 0; d < dim; ++d)
          p[d] = radius + (L - 2 * radius) * u(rng);
        bool free = true;
        for (unsigned int k = 0; k < x.size() && free; ++k)
          free = (x[k] - p).norm() > r[k] + radius;
        if (free)
          {
            x.push_back(p);
            r.push_back(radius);
          }
      }
    for (unsigned int k = 0; k < x.size(); ++k)
      {
        Tensor<1, dim>     v;
        AngularVector<dim> w;
        for (int d = 0; d < dim; ++d)
          v[d] = speed * (2 * u(rng) - 1);
        for (int d = 0; d < axial_dim<dim>; ++d)
          w[d] = speed / r[k] * (2 * u(rng) - 1);
        store.add(store.n_owned(), x[k], r[k], density, 0, v, w);
      }
  }
} // namespace MeltDEM::Testing
