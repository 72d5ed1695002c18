#ifndef meltdem_coupling_near_pairs_h
#define meltdem_coupling_near_pairs_h

#include <meltdem/dem/particle_store.h>
#include <meltdem/dem/wall.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <unordered_map>
#include <vector>

namespace MeltDEM::Coupling
{
  using namespace dealii;

  /**
   * The near-contact partners of the owned particles for the short-range
   * models of the coupling (LubricationLoads, RepulsionLoads): for every
   * owned particle i and every other particle j of @p p (owned or ghost)
   * whose gap h = |x_i - x_j| - R_i - R_j is below @p range [m], calls
   * f(i, j, n, h) with n the unit vector from j to i. Each pair is visited
   * from both sides when both are owned. The particles are binned in cells
   * of width 2 R_max + range, so that every partner lies in the 3^dim cells
   * around the home cell: O(N).
   */
  template <int dim, typename Function>
  void
  for_each_near_pair(const DEM::ParticleStore<dim> &p,
                     const double                   range,
                     Function                     &&f)
  {
    if (!(range > 0) || p.size() < 2)
      return;
    double r_max = 0;
    for (unsigned int i = 0; i < p.size(); ++i)
      r_max = std::max(r_max, p.radius[i]);
    const double width = 2 * r_max + range;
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
    const unsigned int n_cells = std::pow(3, dim);
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      {
        const Key home = key_of(p.position[i]);
        Key       k;
        for (unsigned int c = 0; c < n_cells; ++c)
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
                if (!(h < range) || !(distance > 0))
                  continue;
                f(i, j, n / distance, h);
              }
          }
      }
  }



  /**
   * The walls near the owned particles: for every owned particle i and wall
   * w of @p walls with the gap h = phi_w(x_i) - R_i below @p range [m],
   * calls f(i, wall, n, h) with n the wall's unit normal at x_i (pointing
   * to the particle).
   */
  template <int dim, typename Function>
  void
  for_each_near_wall(const DEM::ParticleStore<dim>                      &p,
                     const std::vector<std::unique_ptr<DEM::Wall<dim>>> &walls,
                     const double                                        range,
                     Function                                          &&f)
  {
    if (!(range > 0))
      return;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      for (const auto &wall : walls)
        {
          Tensor<1, dim> n;
          const double   h = wall->distance(p.position[i], n) - p.radius[i];
          if (h < range)
            f(i, *wall, n, h);
        }
  }
} // namespace MeltDEM::Coupling

#endif
