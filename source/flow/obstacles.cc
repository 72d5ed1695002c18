#include <meltdem/flow/obstacles.h>

#include <algorithm>
#include <cmath>

namespace MeltDEM::Flow
{
  template <int dim>
  void
  ObstacleSet<dim>::reinit(const std::vector<RigidBodyState<dim>> &states,
                           const double                            width)
  {
    obstacles = states;
    band      = width;
    bins.clear();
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
  }



  template <int dim>
  double
  ObstacleSet<dim>::indicator(const unsigned int i, const Point<dim> &x) const
  {
    const double d = x.distance(obstacles[i].centre) - obstacles[i].radius;
    if (band <= 0)
      return d <= 0 ? 1. : 0.;
    // the band lies inside the sphere: -w < d < 0
    if (d <= -band)
      return 1;
    if (d >= 0)
      return 0;
    return 0.5 * (1 - std::sin(M_PI * (d + 0.5 * band) / band));
  }



  template <int dim>
  void
  ObstacleSet<dim>::candidates(const BoundingBox<dim>    &box,
                               std::vector<unsigned int> &indices) const
  {
    indices.clear();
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
            obstacle_velocity += chi * obstacles[i].velocity_at(x);
          }
      }
    if (sum > 0)
      obstacle_velocity /= sum;
    return sum;
  }



  template class ObstacleSet<2>;
  template class ObstacleSet<3>;
} // namespace MeltDEM::Flow
