// Random powder insertion: the size distributions deliver what they are
// given, and the inserter places non-overlapping particles inside its region
// up to the requested volume fraction, reproducibly for a seed, or says why
// it cannot.
#include <meltdem/dem/random_insertion.h>

#include <cmath>
#include <map>

#include "dem_test_helpers.h"
#include <catch2/catch.hpp>

using namespace MeltDEM;
using namespace MeltDEM::Testing;

namespace
{
  InsertionData
  powder_bins(const std::string &basis)
  {
    InsertionData d;
    d.method         = "random";
    d.distribution   = "discrete";
    d.diameters      = "50e-6, 70e-6, 100e-6";
    d.fractions      = "0.2, 0.5, 0.3";
    d.fraction_basis = basis;
    return d;
  }
} // namespace

TEST_CASE("Size distributions deliver their bins, moments and bounds",
          "[dem][insertion]")
{
  // Sampling errors: with n = 2e5 draws a share or a moment is known to
  // about 1/sqrt(n) = 2e-3 relative; the tolerances are 2.5x to 5x that.
  const unsigned int n = 200000;
  std::mt19937_64    rng(7);
  const double       d[3] = {50e-6, 70e-6, 100e-6}, f[3] = {0.2, 0.5, 0.3};

  SECTION("discrete bins by volume and by number, 3D and 2D")
  {
    for (const std::string basis : {"volume", "number"})
      for (const unsigned int dim : {3u, 2u})
        {
          const SizeDistribution   dist(powder_bins(basis), dim);
          std::map<double, double> weight;
          double                   total = 0;
          for (unsigned int i = 0; i < n; ++i)
            {
              const double x = dist.sample(rng);
              const double w = basis == "volume" ? std::pow(x, dim) : 1.;
              weight[x] += w;
              total += w;
            }
          REQUIRE(weight.size() == 3);
          for (int k = 0; k < 3; ++k)
            CHECK(std::abs(weight[d[k]] / total - f[k]) < 0.01);
        }
  }

  SECTION("lognormal: median and deviation of ln d; truncation respected")
  {
    InsertionData data;
    data.distribution    = "lognormal";
    data.median_diameter = 30e-6;
    data.log_deviation   = 0.3;
    data.min_diameter    = 15e-6;
    data.max_diameter    = 60e-6; // exp(+-0.693/0.3 = 2.3 sigma)
    const SizeDistribution dist(data, 3);
    std::vector<double>    logs;
    double                 lo = 1, hi = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        const double x = dist.sample(rng);
        lo             = std::min(lo, x);
        hi             = std::max(hi, x);
        logs.push_back(std::log(x));
      }
    CHECK(lo >= 15e-6);
    CHECK(hi <= 60e-6);
    std::nth_element(logs.begin(), logs.begin() + n / 2, logs.end());
    CHECK(relative_error(std::exp(logs[n / 2]), 30e-6) < 0.005);
    // a normal truncated symmetrically at +-a sigma has variance
    // sigma^2 (1 - 2 a phi(a) / (2 Phi(a) - 1))
    const double a   = std::log(2.) / 0.3;
    const double phi = std::exp(-a * a / 2) / std::sqrt(2 * M_PI);
    const double var = 0.09 * (1 - 2 * a * phi / std::erf(a / std::sqrt(2.)));
    double       m = 0, s = 0;
    for (const double v : logs)
      m += v / n;
    for (const double v : logs)
      s += (v - m) * (v - m) / n;
    CHECK(relative_error(std::sqrt(s), std::sqrt(var)) < 0.01);
  }

  SECTION("uniform and normal: mean within the bounds")
  {
    InsertionData data;
    data.distribution = "uniform";
    data.min_diameter = 40e-6;
    data.max_diameter = 80e-6;
    const SizeDistribution uniform(data, 3);
    data.distribution       = "normal";
    data.mean_diameter      = 60e-6;
    data.diameter_deviation = 5e-6;
    const SizeDistribution normal(data, 3);
    double                 mu = 0, mn = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        mu += uniform.sample(rng) / n;
        mn += normal.sample(rng) / n;
      }
    CHECK(relative_error(mu, 60e-6) < 0.005);
    CHECK(relative_error(mn, 60e-6) < 0.002);
  }

  SECTION("inconsistent input names its parameter")
  {
    InsertionData data = powder_bins("volume");
    data.fractions     = "0.2, 0.8";
    CHECK_THROWS_WITH(SizeDistribution(data, 3),
                      Catch::Contains("Insertion/fractions"));
  }
}

TEST_CASE("Random insertion reaches its volume fraction without overlaps, "
          "reproducibly, or says why not",
          "[dem][insertion]")
{
  const ContactProperties properties = single_material(1e8, 0.3, 4430);
  InsertionData           data       = powder_bins("volume");
  data.lower                         = "0, 0, 0";
  data.upper                         = "0.0008, 0.0006, 0.0005";
  data.volume_fraction               = 0.3;
  data.seed                          = 11;
  const double                                region = 8e-4 * 6e-4 * 5e-4;
  const std::vector<std::unique_ptr<Wall<3>>> no_walls;

  auto run = [&](const InsertionData &d, std::string &shortfall) {
    RandomInserter<3> inserter(d, properties);
    return inserter.insert({}, no_walls, shortfall);
  };

  std::string shortfall;
  const auto  a = run(data, shortfall);
  CHECK(shortfall.empty());
  REQUIRE(a.size() > 100);
  double solid = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    {
      const double r = a[i].radius;
      solid += 4. / 3. * M_PI * r * r * r;
      for (int c = 0; c < 3; ++c)
        {
          // centres inside the region, particles too
          CHECK(a[i].position[c] - r >= -1e-15);
          CHECK(a[i].position[c] + r <= (c == 0 ? 8e-4 :
                                         c == 1 ? 6e-4 :
                                                  5e-4) +
                                          1e-15);
        }
      for (std::size_t j = 0; j < i; ++j)
        if (a[i].position.distance(a[j].position) < r + a[j].radius)
          FAIL("particles " << i << " and " << j << " overlap");
    }
  // reached: at least the target, and at most one largest particle beyond
  const double largest = 4. / 3. * M_PI * std::pow(50e-6, 3);
  CHECK(solid / region >= 0.3);
  CHECK(solid / region <= 0.3 + largest / region);

  // the same seed gives the same powder, another seed another one
  std::string s2;
  const auto  b = run(data, s2);
  REQUIRE(b.size() == a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    CHECK(b[i].position.distance(a[i].position) == 0.);
  data.seed    = 12;
  const auto c = run(data, s2);
  CHECK((c.size() != a.size() ||
         c.front().position.distance(a.front().position) > 0));

  // random sequential insertion jams near 0.38 for spheres: 0.45 is
  // impossible and must be reported (0.5 and more are refused as input)
  data.volume_fraction = 0.45;

  data.attempts = 200;
  std::string why;
  const auto  d = run(data, why);
  CHECK(!why.empty());
  CHECK_THAT(why, Catch::Contains("volume fraction"));
  INFO(why);
}

TEST_CASE("Insertion into a region at a periodic face avoids the particles "
          "beyond it",
          "[dem][insertion]")
{
  // a 2D domain [0, 1] x [0, 2], periodic in x; particles near the faces
  DomainGeometry<2> domain;
  domain.lower                        = Point<2>(0, 0);
  domain.upper                        = Point<2>(1, 2);
  domain.periodic[0]                  = true;
  const std::vector<Point<2>> centres = {Point<2>(0.02, 0.5), // by x = 0
                                         Point<2>(0.5, 0.5),  // inside
                                         Point<2>(0.5, 1.98), // by y = 2
                                         Point<2>(0.5, 1.6)}; // far away
  const std::vector<double>   radii(4, 0.05);
  // the region x in [0.8, 1], y in [0.3, 0.7], margin 0.1
  const auto near = particles_near_region<2>(centres,
                                             radii,
                                             domain,
                                             Point<2>(0.8, 0.3),
                                             Point<2>(1, 0.7),
                                             0.1);
  // the first particle's image across x = 1 at 1.02 is what the region must
  // avoid; the second is 0.3 from the region (beyond margin + radius); y is
  // not periodic, so the third has no image at y = -0.02
  REQUIRE(near.size() == 1);
  CHECK(near[0].first[0] == Approx(1.02).epsilon(1e-14));
  CHECK(near[0].first[1] == Approx(0.5).epsilon(1e-14));
  CHECK(near[0].second == 0.05);

  // an insertion that is given it places nothing over the image: fill the
  // region densely with disks of the same size
  const ContactProperties properties = single_material(1e8, 0.3, 4430);
  InsertionData           data;
  data.method          = "random";
  data.distribution    = "uniform";
  data.min_diameter    = 0.1;
  data.max_diameter    = 0.1;
  data.lower           = "0.8, 0.3";
  data.upper           = "1, 0.7";
  data.volume_fraction = 0.45;
  data.attempts        = 20000;
  data.seed            = 3;
  RandomInserter<2>                           inserter(data, properties);
  const std::vector<std::unique_ptr<Wall<2>>> no_walls;
  std::string                                 shortfall;
  const auto placed = inserter.insert(near, no_walls, shortfall);
  REQUIRE(placed.size() > 3);
  const auto periodic_gap = [&](const ParticleSpec<2> &p) {
    Tensor<1, 2> d = p.position - centres[0];
    d[0] -= std::round(d[0]);
    return d.norm() - p.radius - radii[0];
  };
  for (const auto &p : placed)
    CHECK(periodic_gap(p) >= -1e-14);
  // without the image the same insertion overlaps the particle across the
  // face (the bug this guards against): the test can fail
  RandomInserter<2> blind(data, properties);
  std::string       s2;
  const auto        unaware = blind.insert({}, no_walls, s2);
  double            worst   = 0;
  for (const auto &p : unaware)
    worst = std::min(worst, periodic_gap(p));
  CHECK(worst < -0.01);
}
