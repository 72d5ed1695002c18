#ifndef meltdem_dem_random_insertion_h
#define meltdem_dem_random_insertion_h

#include <meltdem/dem/domain_decomposition.h>
#include <meltdem/dem/particle_insertion.h>

#include <random>
#include <string>
#include <utility>
#include <vector>

namespace MeltDEM::DEM
{
  /**
   * Particle size distribution (diameters), from InsertionData:
   * - uniform in [min, max] (by number);
   * - normal (mean, standard deviation) and lognormal (median, standard
   *   deviation of ln d), by number, truncated to [min, max];
   * - discrete: diameters d_k with fractions f_k by volume (the share of the
   *   solid volume in each bin, the way powder size analyses are given) or
   *   by number.
   */
  class SizeDistribution
  {
  public:
    /// Throws InputError naming the parameter for inconsistent values.
    SizeDistribution(const InsertionData &data, const unsigned int dim);

    /// A random diameter [m].
    double
    sample(std::mt19937_64 &rng) const;

    double
    max_diameter() const
    {
      return largest;
    }

    /// Short description for the log.
    std::string
    description() const;

  private:
    std::string         type;
    double              low = 0, high = 0, mean = 0, spread = 0;
    std::vector<double> diameters,
      cumulative; ///< discrete: bins and number CDF
    double largest = 0;
  };

  /**
   * Random sequential insertion of non-overlapping particles in a box region
   * (InsertionData: lower/upper corner, count or volume fraction, seed),
   * avoiding existing particles and walls. Diameters are drawn first and the
   * particles placed largest first at uniformly random positions inside the
   * region; a particle that finds no free place in 'attempts' tries ends the
   * insertion. The generator state is part of the object (checkpoints).
   */
  template <int dim>
  class RandomInserter
  {
  public:
    RandomInserter(const InsertionData     &data,
                   const ContactProperties &properties);

    /**
     * Particles for one insertion (one wave). @p existing: centres and radii
     * of particles already there (only those near the region matter). If
     * the target cannot be reached, @p shortfall says how far it got and
     * why; otherwise it is left empty.
     */
    std::vector<ParticleSpec<dim>>
    insert(const std::vector<std::pair<Point<dim>, double>> &existing,
           const std::vector<std::unique_ptr<Wall<dim>>>    &walls,
           std::string                                      &shortfall);

    /// The box of the region (for gathering the existing particles).
    const Point<dim> &
    region_lower() const
    {
      return lower;
    }
    const Point<dim> &
    region_upper() const
    {
      return upper;
    }

    /// Largest diameter the distribution yields.
    double
    max_diameter() const
    {
      return distribution.max_diameter();
    }

    const SizeDistribution &
    size_distribution() const
    {
      return distribution;
    }

    std::mt19937_64 &
    random_engine()
    {
      return rng;
    }

    const std::mt19937_64 &
    random_engine() const
    {
      return rng;
    }

  private:
    const InsertionData &data;
    SizeDistribution     distribution;
    Point<dim>           lower, upper;
    double               density;
    Tensor<1, dim>       velocity;
    AngularVector<dim>   angular_velocity;
    std::mt19937_64      rng;
    unsigned int         waves_done = 0;
  };
  /**
   * What an insertion into the box [@p lower, @p upper] must avoid: the
   * particles (centres @p positions, radii @p radii) within @p margin plus
   * their radius of the box, each together with those of its periodic images
   * in the periodic directions of @p domain that are (a region reaching a
   * periodic face meets the particles beyond it).
   */
  template <int dim>
  std::vector<std::pair<Point<dim>, double>>
  particles_near_region(const std::vector<Point<dim>> &positions,
                        const std::vector<double>     &radii,
                        const DomainGeometry<dim>     &domain,
                        const Point<dim>              &lower,
                        const Point<dim>              &upper,
                        const double                   margin);
} // namespace MeltDEM::DEM

#endif
