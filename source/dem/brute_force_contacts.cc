#include <meltdem/dem/brute_force_contacts.h>

#include <algorithm>

namespace MeltDEM::DEM
{
  template <int dim>
  std::vector<std::pair<ParticleId, ParticleId>>
  brute_force_pairs(const ParticleStore<dim> &p, const double gap)
  {
    std::vector<std::pair<ParticleId, ParticleId>> pairs;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      for (unsigned int j = i + 1; j < p.n_owned(); ++j)
        {
          const double reach = p.radius[i] + p.radius[j] + gap;
          if ((p.position[j] - p.position[i]).norm_square() < reach * reach)
            pairs.emplace_back(std::min(p.id[i], p.id[j]),
                               std::max(p.id[i], p.id[j]));
        }
    std::sort(pairs.begin(), pairs.end());
    return pairs;
  }



  template <int dim>
  std::vector<std::pair<ParticleId, unsigned int>>
  brute_force_wall_contacts(
    const ParticleStore<dim>                      &p,
    const std::vector<std::unique_ptr<Wall<dim>>> &walls,
    const double                                   gap)
  {
    std::vector<std::pair<ParticleId, unsigned int>> contacts;
    for (unsigned int w = 0; w < walls.size(); ++w)
      for (unsigned int i = 0; i < p.n_owned(); ++i)
        {
          Tensor<1, dim> normal;
          if (walls[w]->distance(p.position[i], normal) < p.radius[i] + gap)
            contacts.emplace_back(p.id[i], w);
        }
    std::sort(contacts.begin(), contacts.end());
    return contacts;
  }



  template std::vector<std::pair<ParticleId, ParticleId>>
  brute_force_pairs<2>(const ParticleStore<2> &, const double);
  template std::vector<std::pair<ParticleId, ParticleId>>
  brute_force_pairs<3>(const ParticleStore<3> &, const double);
  template std::vector<std::pair<ParticleId, unsigned int>>
  brute_force_wall_contacts<2>(const ParticleStore<2> &,
                               const std::vector<std::unique_ptr<Wall<2>>> &,
                               const double);
  template std::vector<std::pair<ParticleId, unsigned int>>
  brute_force_wall_contacts<3>(const ParticleStore<3> &,
                               const std::vector<std::unique_ptr<Wall<3>>> &,
                               const double);
} // namespace MeltDEM::DEM
