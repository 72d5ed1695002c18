#include <meltdem/coupling/lubrication_loads.h>
#include <meltdem/dem/particle_store.h>

#include <deal.II/base/numbers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace MeltDEM::Coupling
{
  template <int dim>
  LubricationLoads<dim>::LubricationLoads(
    const std::vector<std::unique_ptr<DEM::Wall<dim>>> &walls,
    const double                                        viscosity)
    : walls(walls)
    , viscosity(viscosity)
  {
  }



  template <int dim>
  void
  LubricationLoads<dim>::set(const double range_,
                             const double pair_range_,
                             const double roughness_,
                             const double dt_)
  {
    range       = range_;
    range_pairs = pair_range_;
    roughness   = roughness_;
    dt          = dt_;
  }



  template <int dim>
  double
  LubricationLoads<dim>::smallest_gap(const double radius,
                                      const double mass) const
  {
    // the damping coefficient c = 6 pi mu R_e^2 / h_e must keep c dt / m_e
    // <= 1
    const double stable =
      6 * numbers::PI * viscosity * radius * radius * dt / mass;
    return std::max(roughness * radius, stable);
  }



  template <int dim>
  Tensor<1, dim>
  LubricationLoads<dim>::force(const double          h,
                               const double          h_c,
                               const Tensor<1, dim> &n,
                               const double          v_n,
                               const double          R_e,
                               const double          m_e) const
  {
    const double h_e = std::max(h, smallest_gap(R_e, m_e));
    if (!(h_e < h_c))
      return Tensor<1, dim>();
    return -6 * numbers::PI * viscosity * R_e * R_e * v_n *
           (1 / h_e - 1 / h_c) * n;
  }



  template <int dim>
  void
  LubricationLoads<dim>::add_loads(const DEM::ParticleStore<dim> &p,
                                   const double,
                                   std::vector<RigidBodyLoad<dim>> &loads)
  {
    const unsigned int n_owned = p.n_owned();
    if (range > 0)
      for (unsigned int i = 0; i < n_owned; ++i)
        {
          const double R = p.radius[i];
          for (const auto &wall : walls)
            {
              Tensor<1, dim> n;
              const double   h = wall->distance(p.position[i], n) - R;
              if (!(h < range))
                continue;
              const Point<dim> touching = p.position[i] - R * n;
              const double     v_n =
                (p.predicted_velocity[i] - wall->velocity_at(touching)) * n;
              loads[i].force +=
                force(h, range, n, v_n, R, 1. / p.inverse_mass[i]);
            }
        }
    if (!(range_pairs > 0) || p.size() < 2)
      return;
    // pairs: owned and ghost particles binned in cells of the largest
    // reach 2 R_max + h_c, so that every partner lies in a neighbouring cell
    double r_max = 0;
    for (unsigned int i = 0; i < p.size(); ++i)
      r_max = std::max(r_max, p.radius[i]);
    const double width = 2 * r_max + range_pairs;
    using Key          = std::array<long, dim>;
    const auto key_of  = [&](const Point<dim> &x) {
      Key k;
      for (int d = 0; d < dim; ++d)
        k[d] = static_cast<long>(std::floor(x[d] / width));
      return k;
    };
    const auto hash = [](const Key &k) {
      std::size_t h = 0;
      for (const long c : k)
        h = h * 1000003u + static_cast<std::size_t>(c);
      return h;
    };
    std::unordered_map<Key, std::vector<unsigned int>, decltype(hash)> bins(
      2 * p.size(),
      hash);
    for (unsigned int i = 0; i < p.size(); ++i)
      bins[key_of(p.position[i])].push_back(i);
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        const Key home = key_of(p.position[i]);
        Key       k;
        // the 3^dim cells around the home cell
        for (unsigned int c = 0; c < std::pow(3, dim); ++c)
          {
            unsigned int rest = c;
            for (int d = 0; d < dim; ++d, rest /= 3)
              k[d] = home[d] + static_cast<long>(rest % 3) - 1;
            const auto it = bins.find(k);
            if (it == bins.end())
              continue;
            for (const unsigned int j : it->second)
              {
                if (j == i)
                  continue;
                Tensor<1, dim> n        = p.position[i] - p.position[j];
                const double   distance = n.norm();
                const double   h        = distance - p.radius[i] - p.radius[j];
                if (!(h < range_pairs) || !(distance > 0))
                  continue;
                n /= distance;
                const double R_e =
                  p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
                const double m_e = 1. / (p.inverse_mass[i] + p.inverse_mass[j]);
                const double v_n =
                  (p.predicted_velocity[i] - p.predicted_velocity[j]) * n;
                loads[i].force += force(h, range_pairs, n, v_n, R_e, m_e);
              }
          }
      }
  }



  template class LubricationLoads<2>;
  template class LubricationLoads<3>;
} // namespace MeltDEM::Coupling
