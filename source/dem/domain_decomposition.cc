#include <meltdem/core/mpi_utilities.h>
#include <meltdem/dem/domain_decomposition.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace MeltDEM::DEM
{
  template <int dim>
  DomainDecomposition<dim>::DomainDecomposition(
    const MPI_Comm             comm,
    const DomainGeometry<dim> &geometry)
    : comm(comm)
    , my_rank(Utilities::MPI::this_mpi_process(comm))
    , size(Utilities::MPI::n_mpi_processes(comm))
    , domain(geometry)
  {
    // the factorisation of size into dim factors with the smallest cut area
    double                        best = std::numeric_limits<double>::max();
    std::array<unsigned int, dim> trial;
    const std::function<void(int, unsigned int)> search =
      [&](const int d, const unsigned int rest) {
        if (d == dim - 1)
          {
            trial[d]    = rest;
            double area = 0, longest = 0;
            for (int a = 0; a < dim; ++a)
              longest = std::max(longest, domain.length(a));
            for (int a = 0; a < dim; ++a)
              {
                double face = 1;
                for (int b = 0; b < dim; ++b)
                  if (b != a)
                    face *= domain.length(b) / longest;
                area += (trial[a] - 1.) * face;
              }
            if (area < best)
              {
                best = area;
                n    = trial;
              }
            return;
          }
        for (unsigned int f = 1; f <= rest; ++f)
          if (rest % f == 0)
            {
              trial[d] = f;
              search(d + 1, rest / f);
            }
      };
    n.fill(1);
    search(0, size);
    unsigned int r = my_rank;
    for (int d = 0; d < dim; ++d)
      {
        my_coordinates[d] = r % n[d];
        r /= n[d];
        cut[d].resize(n[d] + 1);
        for (unsigned int k = 0; k <= n[d]; ++k)
          cut[d][k] = domain.lower[d] + domain.length(d) * k / n[d];
      }
  }



  template <int dim>
  void
  DomainDecomposition<dim>::set_cuts(
    const std::array<std::vector<double>, dim> &cuts)
  {
    cut = cuts;
  }



  template <int dim>
  void
  DomainDecomposition<dim>::balance(const ParticleStore<dim> &particles)
  {
    if (size == 1)
      return;
    // global histograms of the coordinates, then quantiles
    const unsigned int bins = 4096;
    for (int d = 0; d < dim; ++d)
      {
        if (n[d] == 1)
          continue;
        std::vector<double> histogram(bins, 0.);
        for (unsigned int i = 0; i < particles.n_owned(); ++i)
          {
            const double u =
              (particles.position[i][d] - domain.lower[d]) / domain.length(d);
            const int b = std::clamp(static_cast<int>(u * bins),
                                     0,
                                     static_cast<int>(bins) - 1);
            histogram[b] += 1;
          }
        sum_over_ranks(histogram, comm);
        double total = 0;
        for (const double h : histogram)
          total += h;
        if (total == 0)
          continue;
        double       accumulated = 0;
        unsigned int k           = 1;
        for (unsigned int b = 0; b < bins && k < n[d]; ++b)
          {
            accumulated += histogram[b];
            while (k < n[d] && accumulated >= total * k / n[d])
              {
                cut[d][k] =
                  domain.lower[d] + domain.length(d) * (b + 1.) / bins;
                ++k;
              }
          }
        // keep the cuts strictly increasing
        for (unsigned int c = 1; c < n[d]; ++c)
          cut[d][c] =
            std::max(cut[d][c], cut[d][c - 1] + 1e-9 * domain.length(d));
      }
  }



  template <int dim>
  unsigned int
  DomainDecomposition<dim>::interval(const double x, const int d) const
  {
    const auto it = std::upper_bound(cut[d].begin() + 1, cut[d].end() - 1, x);
    return it - (cut[d].begin() + 1);
  }



  template <int dim>
  unsigned int
  DomainDecomposition<dim>::owner(const Point<dim> &x) const
  {
    unsigned int r = 0;
    for (int d = dim - 1; d >= 0; --d)
      r = r * n[d] + interval(x[d], d);
    return r;
  }



  template <int dim>
  void
  DomainDecomposition<dim>::for_each_box_near(
    const Point<dim>                                                &x,
    const double                                                     reach,
    const std::function<void(unsigned int, const Tensor<1, dim> &)> &f) const
  {
    // per direction: the (box index, shift) pairs within reach
    std::array<std::vector<std::pair<unsigned int, double>>, dim> candidates;
    for (int d = 0; d < dim; ++d)
      {
        const int images = domain.periodic[d] ? 1 : 0;
        for (int image = -images; image <= images; ++image)
          {
            const double shift = image * domain.length(d);
            const double xs    = x[d] + shift;
            for (unsigned int k = 0; k < n[d]; ++k)
              if (xs > cut[d][k] - reach && xs < cut[d][k + 1] + reach)
                candidates[d].emplace_back(k, shift);
          }
      }
    for (int d = 0; d < dim; ++d)
      if (candidates[d].empty())
        return;
    std::array<std::size_t, dim> index{};
    for (;;)
      {
        unsigned int   r = 0;
        Tensor<1, dim> shift;
        for (int d = dim - 1; d >= 0; --d)
          {
            r        = r * n[d] + candidates[d][index[d]].first;
            shift[d] = candidates[d][index[d]].second;
          }
        if (r != my_rank || shift.norm_square() > 0)
          f(r, shift);
        int d = 0;
        for (; d < dim; ++d)
          {
            if (++index[d] < candidates[d].size())
              break;
            index[d] = 0;
          }
        if (d == dim)
          break;
      }
  }



  template <int dim>
  Point<dim>
  DomainDecomposition<dim>::wrap(const Point<dim> &x) const
  {
    Point<dim> y = x;
    for (int d = 0; d < dim; ++d)
      if (domain.periodic[d])
        {
          const double L = domain.length(d);
          while (y[d] < domain.lower[d])
            y[d] += L;
          while (y[d] >= domain.upper[d])
            y[d] -= L;
        }
    return y;
  }



  template <int dim>
  bool
  DomainDecomposition<dim>::is_outside(const Point<dim> &x) const
  {
    for (int d = 0; d < dim; ++d)
      if (!domain.periodic[d] &&
          !(x[d] >= domain.lower[d] && x[d] <= domain.upper[d]))
        return true;
    return false;
  }



  template class DomainDecomposition<2>;
  template class DomainDecomposition<3>;
} // namespace MeltDEM::DEM
