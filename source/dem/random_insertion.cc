#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/dem/random_insertion.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

namespace MeltDEM::DEM
{
  namespace
  {
    std::vector<double>
    numbers(const std::string &text, const std::string &parameter)
    {
      std::vector<double> values;
      for (const auto &entry : split_list(text))
        {
          const double v = to_number(entry);
          check_input(std::isfinite(v) && v >= 0,
                      "parameter '" + parameter + "'",
                      "'" + entry + "' is not a number >= 0",
                      "a comma separated list of numbers >= 0");
          values.push_back(v);
        }
      return values;
    }
  } // namespace



  SizeDistribution::SizeDistribution(const InsertionData &d,
                                     const unsigned int   dim)
    : type(d.distribution)
  {
    const std::string where = "parameter 'Insertion/";
    if (type != "discrete")
      {
        check_input(d.min_diameter > 0 && d.max_diameter >= d.min_diameter &&
                      std::isfinite(d.max_diameter),
                    where + "max diameter'",
                    "min diameter " + to_string(d.min_diameter) +
                      ", max diameter " + to_string(d.max_diameter),
                    "0 < min diameter <= max diameter");
        low     = d.min_diameter;
        high    = d.max_diameter;
        largest = high;
      }
    if (type == "normal")
      {
        check_input(d.mean_diameter > 0 && d.diameter_deviation >= 0,
                    where + "mean diameter'",
                    "mean " + to_string(d.mean_diameter) + ", deviation " +
                      to_string(d.diameter_deviation),
                    "mean > 0 and deviation >= 0");
        check_input(
          d.mean_diameter + 3 * d.diameter_deviation > low &&
            d.mean_diameter - 3 * d.diameter_deviation < high,
          where + "mean diameter'",
          "the distribution has almost no mass inside min..max diameter",
          "min diameter < mean + 3 deviations and mean - 3 deviations < max diameter");
        mean   = d.mean_diameter;
        spread = d.diameter_deviation;
      }
    else if (type == "lognormal")
      {
        check_input(d.median_diameter > 0 && d.log_deviation >= 0,
                    where + "median diameter'",
                    "median " + to_string(d.median_diameter) +
                      ", log deviation " + to_string(d.log_deviation),
                    "median > 0 and log deviation >= 0");
        mean   = std::log(d.median_diameter);
        spread = d.log_deviation;
        check_input(
          mean + 3 * spread > std::log(low) &&
            mean - 3 * spread < std::log(high),
          where + "median diameter'",
          "the distribution has almost no mass inside min..max diameter",
          "min < median exp(3 sigma) and median exp(-3 sigma) < max");
      }
    else if (type == "discrete")
      {
        diameters = numbers(d.diameters, "Insertion/diameters");
        const std::vector<double> shares =
          numbers(d.fractions, "Insertion/fractions");
        check_input(diameters.size() == shares.size(),
                    where + "fractions'",
                    std::to_string(shares.size()) + " fractions for " +
                      std::to_string(diameters.size()) + " diameters",
                    "one fraction per diameter");
        double total = 0;
        for (std::size_t k = 0; k < diameters.size(); ++k)
          {
            check_input(diameters[k] > 0,
                        where + "diameters'",
                        "diameter " + to_string(diameters[k]),
                        "diameters > 0");
            // number weight of the bin: a volume share divided by d^dim
            const double w = d.fraction_basis == "volume" ?
                               shares[k] / std::pow(diameters[k], dim) :
                               shares[k];
            total += w;
            cumulative.push_back(total);
            largest = std::max(largest, diameters[k]);
          }
        check_input(total > 0,
                    where + "fractions'",
                    "all fractions are zero",
                    "fractions summing to > 0");
        for (auto &c : cumulative)
          c /= total;
      }
  }



  double
  SizeDistribution::sample(std::mt19937_64 &rng) const
  {
    std::uniform_real_distribution<double> u(0., 1.);
    if (type == "uniform")
      return low + (high - low) * u(rng);
    if (type == "discrete")
      {
        const double x = u(rng);
        const auto   k =
          std::lower_bound(cumulative.begin(), cumulative.end(), x) -
          cumulative.begin();
        return diameters[std::min<std::size_t>(k, diameters.size() - 1)];
      }
    std::normal_distribution<double> g(mean, spread);
    for (;;)
      {
        const double value = type == "normal" ? g(rng) : std::exp(g(rng));
        if (value >= low && value <= high)
          return value;
      }
  }



  std::string
  SizeDistribution::description() const
  {
    std::ostringstream s;
    if (type == "uniform")
      s << "uniform diameters " << low << " - " << high << " m";
    else if (type == "normal")
      s << "normal diameters, mean " << mean << " m, deviation " << spread
        << " m, in " << low << " - " << high;
    else if (type == "lognormal")
      s << "lognormal diameters, median " << std::exp(mean)
        << " m, log deviation " << spread << ", in " << low << " - " << high;
    else
      {
        s << "discrete diameters";
        for (std::size_t k = 0; k < diameters.size(); ++k)
          s << " " << diameters[k] << " ("
            << 100 * (cumulative[k] - (k ? cumulative[k - 1] : 0)) << "%)";
        s << " by number";
      }
    return s.str();
  }



  template <int dim>
  RandomInserter<dim>::RandomInserter(const InsertionData     &data,
                                      const ContactProperties &properties)
    : data(data)
    , distribution(data, dim)
    , rng(data.seed)
  {
    lower = Point<dim>(parse_vector<dim>(data.lower, "Insertion/lower corner"));
    upper = Point<dim>(parse_vector<dim>(data.upper, "Insertion/upper corner"));
    for (int d = 0; d < dim; ++d)
      check_input(
        upper[d] - lower[d] > distribution.max_diameter(),
        "parameter 'Insertion/upper corner'",
        "the insertion region is not wider than the largest diameter in direction " +
          std::to_string(d),
        "upper - lower > max diameter in every direction");
    check_input(data.material < properties.size(),
                "parameter 'Insertion/material'",
                "material " + std::to_string(data.material) + " is not defined",
                "an index below Materials/number of materials = " +
                  std::to_string(properties.size()));
    check_input(data.count > 0 ||
                  (data.volume_fraction > 0 && data.volume_fraction < 0.5),
                "parameter 'Insertion/volume fraction'",
                "phi = " + to_string(data.volume_fraction) + " with count = 0",
                "0 < phi < 0.5, or a count > 0");
    check_input(data.waves >= 1 && (data.waves == 1 || data.wave_interval > 0),
                "parameter 'Insertion/wave interval'",
                std::to_string(data.waves) + " waves every " +
                  to_string(data.wave_interval) + " s",
                "waves >= 1 and, for several waves, an interval > 0");
    check_input(data.attempts >= 1,
                "parameter 'Insertion/attempts'",
                "0 attempts",
                "attempts >= 1");
    density          = data.density > 0 ? data.density :
                                          properties.material(data.material).density;
    velocity         = parse_vector<dim>(data.velocity, "Insertion/velocity");
    angular_velocity = parse_axial_vector<dim>(data.angular_velocity,
                                               "Insertion/angular velocity");
  }



  template <int dim>
  std::vector<ParticleSpec<dim>>
  RandomInserter<dim>::insert(
    const std::vector<std::pair<Point<dim>, double>> &existing,
    const std::vector<std::unique_ptr<Wall<dim>>>    &walls,
    std::string                                      &shortfall)
  {
    shortfall.clear();
    ++waves_done;
    double region_volume = 1;
    for (int d = 0; d < dim; ++d)
      region_volume *= upper[d] - lower[d];
    const auto solid = [](const double diameter) {
      return dim == 3 ? M_PI / 6 * diameter * diameter * diameter :
                        M_PI / 4 * diameter * diameter;
    };

    // the diameters of this wave, largest first
    std::vector<double> sizes;
    if (data.count > 0)
      for (unsigned int k = 0; k < data.count; ++k)
        sizes.push_back(distribution.sample(rng));
    else
      for (double volume = 0; volume < data.volume_fraction * region_volume;)
        {
          sizes.push_back(distribution.sample(rng));
          volume += solid(sizes.back());
          if (sizes.size() > 50000000)
            break;
        }
    std::sort(sizes.begin(), sizes.end(), std::greater<>());

    // hash grid of cell size max diameter over existing and new particles
    double r_max = 0.5 * distribution.max_diameter();
    for (const auto &e : existing)
      r_max = std::max(r_max, e.second);
    const double                                             h = 2 * r_max;
    std::unordered_map<long long, std::vector<unsigned int>> cells;
    std::vector<std::pair<Point<dim>, double>>               placed = existing;
    const auto cell_of = [&](const Point<dim> &x) {
      std::array<long long, dim> c;
      for (int d = 0; d < dim; ++d)
        c[d] = static_cast<long long>(std::floor((x[d] - lower[d]) / h));
      return c;
    };
    const auto key = [](const std::array<long long, dim> &c) {
      long long k = 0;
      for (int d = 0; d < dim; ++d)
        k = k * 2097152 + (c[d] & 2097151);
      return k;
    };
    for (unsigned int k = 0; k < placed.size(); ++k)
      cells[key(cell_of(placed[k].first))].push_back(k);
    const auto is_free = [&](const Point<dim> &x, const double r) {
      const auto                 c = cell_of(x);
      std::array<long long, dim> o;
      for (int m = 0; m < (dim == 2 ? 9 : 27); ++m)
        {
          int rest = m;
          for (int d = 0; d < dim; ++d)
            {
              o[d] = c[d] + (rest % 3) - 1;
              rest /= 3;
            }
          const auto it = cells.find(key(o));
          if (it != cells.end())
            for (const unsigned int q : it->second)
              {
                const double reach = r + placed[q].second;
                if ((placed[q].first - x).norm_square() < reach * reach)
                  return false;
              }
        }
      Tensor<1, dim> normal;
      for (const auto &wall : walls)
        if (wall->distance(x, normal) < r)
          return false;
      return true;
    };

    std::uniform_real_distribution<double> u(0., 1.);
    std::vector<ParticleSpec<dim>>         out;
    double                                 inserted_volume = 0;
    for (const double diameter : sizes)
      {
        const double r     = 0.5 * diameter;
        bool         found = false;
        Point<dim>   x;
        for (unsigned int attempt = 0; attempt < data.attempts && !found;
             ++attempt)
          {
            for (int d = 0; d < dim; ++d)
              x[d] = lower[d] + r + (upper[d] - lower[d] - 2 * r) * u(rng);
            found = is_free(x, r);
          }
        if (!found)
          {
            std::ostringstream s;
            s << "wave " << waves_done << " placed " << out.size() << " of "
              << sizes.size() << " particles (solid fraction "
              << inserted_volume / region_volume
              << " of the region): a particle of "
              << "diameter " << diameter << " m found no free place in "
              << data.attempts
              << " random tries. Random sequential addition cannot pack beyond about "
              << (dim == 3 ? "0.38" : "0.55")
              << "; enlarge the region (Insertion/lower and upper corner), lower the count or volume "
                 "fraction, insert in several waves, or raise Insertion/attempts.";
            shortfall = s.str();
            break;
          }
        cells[key(cell_of(x))].push_back(placed.size());
        placed.emplace_back(x, r);
        ParticleSpec<dim> p;
        p.position         = x;
        p.radius           = r;
        p.density          = density;
        p.material         = data.material;
        p.velocity         = velocity;
        p.angular_velocity = angular_velocity;
        p.origin = "random insertion, wave " + std::to_string(waves_done);
        out.push_back(p);
        inserted_volume += solid(diameter);
      }
    return out;
  }



  template <int dim>
  std::vector<std::pair<Point<dim>, double>>
  particles_near_region(const std::vector<Point<dim>> &positions,
                        const std::vector<double>     &radii,
                        const DomainGeometry<dim>     &domain,
                        const Point<dim>              &lower,
                        const Point<dim>              &upper,
                        const double                   margin)
  {
    AssertDimension(positions.size(), radii.size());
    std::vector<std::pair<Point<dim>, double>> near;
    int                                        images = 1;
    for (int d = 0; d < dim; ++d)
      images *= 3;
    for (std::size_t i = 0; i < positions.size(); ++i)
      for (int image = 0; image < images; ++image)
        {
          // image: a shift of -1, 0 or +1 periods per direction
          Point<dim> x      = positions[i];
          bool       inside = true;
          for (int d = 0, rest = image; d < dim && inside; ++d, rest /= 3)
            {
              const int shift = rest % 3 - 1;
              if (shift != 0 && !domain.periodic[d])
                inside = false;
              x[d] += shift * domain.length(d);
              inside = inside && x[d] > lower[d] - margin - radii[i] &&
                       x[d] < upper[d] + margin + radii[i];
            }
          if (inside)
            near.emplace_back(x, radii[i]);
        }
    return near;
  }



  template class RandomInserter<2>;
  template class RandomInserter<3>;
  template std::vector<std::pair<Point<2>, double>>
  particles_near_region<2>(const std::vector<Point<2>> &,
                           const std::vector<double> &,
                           const DomainGeometry<2> &,
                           const Point<2> &,
                           const Point<2> &,
                           const double);
  template std::vector<std::pair<Point<3>, double>>
  particles_near_region<3>(const std::vector<Point<3>> &,
                           const std::vector<double> &,
                           const DomainGeometry<3> &,
                           const Point<3> &,
                           const Point<3> &,
                           const double);
} // namespace MeltDEM::DEM
