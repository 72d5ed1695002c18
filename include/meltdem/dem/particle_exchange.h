#ifndef meltdem_dem_particle_exchange_h
#define meltdem_dem_particle_exchange_h

#include <meltdem/core/mpi_utilities.h>
#include <meltdem/dem/contact_records.h>
#include <meltdem/dem/domain_decomposition.h>
#include <meltdem/dem/particle_store.h>

#include <vector>

namespace MeltDEM::DEM
{
  /**
   * Moves particles between the ranks of a DomainDecomposition: migration of
   * owned particles (with their contact records) to the rank whose box
   * contains them, and ghosts: copies of the particles of all ranks closer
   * than the interaction cutoff to this rank's box, periodic images
   * included (with one rank these are the only ghosts). The ghosts are
   * refreshed every step from their owners (update_ghosts()) until the next
   * build. All functions are collective.
   */
  template <int dim>
  class ParticleExchange
  {
  public:
    /**
     * Wrap positions along periodic directions, remove particles outside the
     * domain (returns their number, summed over ranks) and send the others
     * to the rank owning their position. No ghosts may exist.
     */
    unsigned long
    migrate(ParticleStore<dim>             &particles,
            ContactRecords<dim>            &records,
            const DomainDecomposition<dim> &domain);

    /// Append the ghosts for interaction cutoff @p cutoff.
    void
    create_ghosts(ParticleStore<dim>             &particles,
                  const DomainDecomposition<dim> &domain,
                  const double                    cutoff);

    /// Copy position, velocities and predicted velocities of every ghost's
    /// owner (shifted for periodic images) into the ghost.
    void
    update_ghosts(ParticleStore<dim> &particles) const;

    /// Number of ghosts this rank received at the last create_ghosts().
    unsigned int
    n_ghosts() const
    {
      return ghosts;
    }

  private:
    struct SendEntry
    {
      unsigned int   index;
      Tensor<1, dim> shift;
    };
    MPI_Comm                            comm    = MPI_COMM_SELF;
    unsigned int                        my_rank = 0;
    std::vector<std::vector<SendEntry>> send_lists; ///< per destination rank
    std::vector<unsigned int> receive_start; ///< first ghost from each rank
    std::vector<unsigned int> receive_count;
    unsigned int              ghosts = 0;
  };

} // namespace MeltDEM::DEM

#endif
