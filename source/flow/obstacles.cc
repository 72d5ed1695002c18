#include <meltdem/flow/obstacles.h>

#include <algorithm>
#include <cmath>

namespace MeltDEM::Flow
{
  template <int dim>
  void
  ObstacleSet<dim>::reinit(const std::vector<RigidBodyState<dim>> &states,
                           const double                            width,
                           const double                            relief_gap)
  {
    obstacles = states;
    band      = width;
    relief    = relief_gap;
    bins.clear();
    // read by indicator() only with relief
    relief_obstacles.clear();
    relief_wall_ids.clear();
    if (obstacles.empty())
      return;
    // bins of the size of the largest obstacle with its band
    double     reach = 0;
    Point<dim> lo = obstacles[0].centre, hi = obstacles[0].centre;
    for (const auto &o : obstacles)
      {
        reach = std::max(reach, o.radius);
        for (int d = 0; d < dim; ++d)
          {
            lo[d] = std::min(lo[d], o.centre[d]);
            hi[d] = std::max(hi[d], o.centre[d]);
          }
      }
    bin_size            = 2 * reach;
    origin              = lo;
    std::size_t n_total = 1;
    for (int d = 0; d < dim; ++d)
      {
        n_bins[d] = 1 + static_cast<unsigned int>(
                          std::min(1e6, (hi[d] - lo[d]) / bin_size));
        n_total *= n_bins[d];
      }
    bins.resize(n_total);
    for (unsigned int i = 0; i < obstacles.size(); ++i)
      {
        std::size_t key = 0;
        for (int d = dim - 1; d >= 0; --d)
          key = key * n_bins[d] +
                std::min<unsigned int>(n_bins[d] - 1,
                                       (obstacles[i].centre[d] - origin[d]) /
                                         bin_size);
        bins[key].push_back(i);
      }
    if (relief > 0)
      find_relief_partners();
  }



  template <int dim>
  void
  ObstacleSet<dim>::set_relief_walls(const std::vector<ReliefWall> &walls)
  {
    relief_walls = walls;
  }



  template <int dim>
  void
  ObstacleSet<dim>::set_solids(
    const std::vector<const SolidRegion<dim> *> &solid_list)
  {
    solids = solid_list;
  }



  template <int dim>
  void
  ObstacleSet<dim>::find_relief_partners()
  {
    relief_obstacles.assign(obstacles.size(), {});
    relief_wall_ids.assign(obstacles.size(), {});
    std::vector<unsigned int> near;
    for (unsigned int i = 0; i < obstacles.size(); ++i)
      {
        const auto  &o     = obstacles[i];
        const double reach = o.radius + relief + band;
        Point<dim>   lo = o.centre, hi = o.centre;
        for (int d = 0; d < dim; ++d)
          {
            lo[d] -= reach;
            hi[d] += reach;
          }
        candidates(BoundingBox<dim>(std::make_pair(lo, hi)), near);
        for (const unsigned int j : near)
          if (j != i && !is_solid(j) &&
              o.centre.distance(obstacles[j].centre) <
                reach + obstacles[j].radius)
            relief_obstacles[i].push_back(j);
        for (unsigned int k = 0; k < relief_walls.size(); ++k)
          if ((o.centre - relief_walls[k].point) * relief_walls[k].normal <
              reach)
            relief_wall_ids[i].push_back(k);
      }
  }



  template <int dim>
  double
  ObstacleSet<dim>::relief_factor(const double distance) const
  {
    if (distance >= relief + band)
      return 1;
    if (distance <= relief)
      return 0;
    return 0.5 * (1 - std::cos(M_PI * (distance - relief) / band));
  }



  template <int dim>
  double
  ObstacleSet<dim>::heaviside(const double d) const
  {
    if (band <= 0 ? d > 0 : d >= 0)
      return 0;
    // the band lies inside the body: -w < d < 0
    return d <= -band ? 1. :
                        0.5 * (1 - std::sin(M_PI * (d + 0.5 * band) / band));
  }



  template <int dim>
  double
  ObstacleSet<dim>::indicator(const unsigned int i, const Point<dim> &x) const
  {
    if (is_solid(i))
      return heaviside(solids[i - obstacles.size()]->signed_distance(x));
    double chi =
      heaviside(x.distance(obstacles[i].centre) - obstacles[i].radius);
    if (chi > 0 && relief > 0)
      {
        for (const unsigned int j : relief_obstacles[i])
          chi *= relief_factor(x.distance(obstacles[j].centre) -
                               obstacles[j].radius);
        for (const unsigned int k : relief_wall_ids[i])
          chi *=
            relief_factor((x - relief_walls[k].point) * relief_walls[k].normal);
      }
    return chi;
  }



  template <int dim>
  void
  ObstacleSet<dim>::candidates(const BoundingBox<dim>    &box,
                               std::vector<unsigned int> &indices) const
  {
    indices.clear();
    if (!solids.empty())
      {
        // |grad d| <= 1: no point of the box lies deeper than d(centre)
        // minus half its diagonal
        const auto      &corners = box.get_boundary_points();
        const Point<dim> centre  = 0.5 * (corners.first + corners.second);
        const double     half    = 0.5 * corners.first.distance(corners.second);
        for (unsigned int k = 0; k < solids.size(); ++k)
          if (solids[k]->signed_distance(centre) < half)
            indices.push_back(obstacles.size() + k);
      }
    if (obstacles.empty())
      return;
    // a centre within reach of the box lies in the box grown by the reach
    const double          reach = 0.5 * bin_size;
    std::array<long, dim> first, last;
    const auto           &corners = box.get_boundary_points();
    for (int d = 0; d < dim; ++d)
      {
        first[d] =
          std::max<long>(0,
                         std::floor((corners.first[d] - reach - origin[d]) /
                                    bin_size));
        last[d] =
          std::min<long>(long(n_bins[d]) - 1,
                         std::floor((corners.second[d] + reach - origin[d]) /
                                    bin_size));
        if (first[d] > last[d])
          return;
      }
    std::array<long, dim> c = first;
    for (;;)
      {
        std::size_t key = 0;
        for (int d = dim - 1; d >= 0; --d)
          key = key * n_bins[d] + c[d];
        for (const unsigned int i : bins[key])
          {
            // exact test: distance from the centre to the box
            double dist2 = 0;
            for (int d = 0; d < dim; ++d)
              {
                const double x = obstacles[i].centre[d];
                const double g =
                  std::max({corners.first[d] - x, 0., x - corners.second[d]});
                dist2 += g * g;
              }
            const double r = obstacles[i].radius;
            if (dist2 <= r * r)
              indices.push_back(i);
          }
        int d = 0;
        for (; d < dim; ++d)
          {
            if (++c[d] <= last[d])
              break;
            c[d] = first[d];
          }
        if (d == dim)
          break;
      }
  }



  template <int dim>
  double
  ObstacleSet<dim>::mask(const Point<dim>                &x,
                         const std::vector<unsigned int> &near,
                         Tensor<1, dim> &obstacle_velocity) const
  {
    double sum        = 0;
    obstacle_velocity = 0;
    for (const unsigned int i : near)
      {
        const double chi = indicator(i, x);
        if (chi > 0)
          {
            sum += chi;
            obstacle_velocity +=
              chi * (is_solid(i) ? solids[i - obstacles.size()]->velocity(x) :
                                   obstacles[i].velocity_at(x));
          }
      }
    if (sum > 0)
      obstacle_velocity /= sum;
    return sum;
  }



  template <int dim>
  double
  ObstacleSet<dim>::solids_mask(const Point<dim> &x,
                                Tensor<1, dim>   &solid_velocity) const
  {
    double sum     = 0;
    solid_velocity = 0;
    for (const auto *solid : solids)
      {
        const double chi = heaviside(solid->signed_distance(x));
        if (chi > 0)
          {
            sum += chi;
            solid_velocity += chi * solid->velocity(x);
          }
      }
    if (sum > 0)
      solid_velocity /= sum;
    return sum;
  }



  template class ObstacleSet<2>;
  template class ObstacleSet<3>;
} // namespace MeltDEM::Flow
