#ifndef meltdem_dem_dem_solver_h
#define meltdem_dem_dem_solver_h

#include <meltdem/core/section_timer.h>
#include <meltdem/dem/contact_batch.h>
#include <meltdem/dem/contact_detection.h>
#include <meltdem/dem/contact_properties.h>
#include <meltdem/dem/contact_records.h>
#include <meltdem/dem/domain_decomposition.h>
#include <meltdem/dem/particle_exchange.h>
#include <meltdem/dem/particle_insertion.h>
#include <meltdem/dem/particle_load_source.h>
#include <meltdem/dem/particle_store.h>
#include <meltdem/dem/wall.h>

#include <memory>
#include <vector>

namespace MeltDEM::DEM
{
  /// Settings of a DEMSolver that are not material properties.
  template <int dim>
  struct DEMSolverSettings
  {
    /// Gravitational acceleration [m/s^2].
    Tensor<1, dim> gravity;
    /// Verlet skin [m]; 0: a tenth of the largest particle diameter.
    double skin = 0;
    /// Stop with an error when an overlap exceeds this fraction of the
    /// smaller radius of the pair.
    double overlap_limit = 0.5;
    /// The domain: particles leaving it along a non-periodic direction are
    /// removed (counted in n_lost()), periodic directions wrap. Without it
    /// (use_domain = false) space is unbounded (one rank only).
    bool                use_domain = false;
    DomainGeometry<dim> domain;
    /// Sort the particles by bin at every k-th list build (0: never).
    unsigned int sort_interval = 1;
    /// Re-balance the ranks' boxes at every k-th list build (0: only at
    /// initialisation).
    unsigned int rebalance_interval = 0;
  };

  /// Sums over all owned particles and contacts at the current time.
  template <int dim>
  struct DEMStatistics
  {
    double             translational_kinetic_energy = 0; ///< sum 1/2 m v^2 [J]
    double             rotational_kinetic_energy    = 0; ///< sum 1/2 I w^2 [J]
    double             gravitational_energy         = 0; ///< -sum m g.x [J]
    double             elastic_energy = 0; ///< Hertz + springs [J]
    Tensor<1, dim>     linear_momentum;    ///< sum m v
    AngularVector<dim> angular_momentum;   ///< sum x x m v + I w, about 0
    unsigned int       n_particles       = 0;
    unsigned int       n_pair_contacts   = 0;
    unsigned int       n_wall_contacts   = 0;
    double             max_overlap_ratio = 0; ///< max delta / min(R_i, R_j)
  };

  /**
   * The discrete element solver: particle store, contact detection, contact
   * kernels and velocity Verlet time integration of positions, velocities
   * and rotations.
   *
   * One step of size dt (velocity Verlet, forces never one step late):
   *   v(t+dt/2) = v(t) + dt/2 a(t),  x(t+dt) = x(t) + dt v(t+dt/2),
   *   forces at t+dt from x(t+dt), with the dashpots seeing the predicted
   *   v(t+dt) ~ v(t+dt/2) + dt/2 a(t) and the springs integrated with
   *   v(t+dt/2) (both second order),
   *   v(t+dt) = v(t+dt/2) + dt/2 a(t+dt);
   * the same for the angular velocity with the torques.
   */
  template <int dim>
  class DEMSolver
  {
  public:
    DEMSolver(const ContactProperties      &properties,
              const DEMSolverSettings<dim> &settings,
              const double                  disk_thickness = 0,
              const MPI_Comm                comm           = MPI_COMM_WORLD);

    ParticleStore<dim> &
    particles()
    {
      return store;
    }
    const ParticleStore<dim> &
    particles() const
    {
      return store;
    }

    void
    add_wall(std::unique_ptr<Wall<dim>> wall);

    const std::vector<std::unique_ptr<Wall<dim>>> &
    walls() const
    {
      return wall_list;
    }

    /**
     * Add particles during a run (collective; the particles are given on
     * any one rank, typically 0): they join the store and the contact lists
     * are rebuilt. Before initialize() they are only stored.
     */
    void
    add_particles(const std::vector<ParticleSpec<dim>> &particles,
                  const ParticleId                      first_id);

    /// Register an outside load model (not owned).
    void
    add_load_source(ParticleLoadSource<dim> &source);

    /**
     * Replace the external loads of the last force evaluation by what the
     * load sources give now, so that a load changed between steps (a
     * coupling's, after each flow step) acts from the next half kick on and
     * not one step late (collective when a source is).
     */
    void
    refresh_external_loads();

    /// Balance the ranks, build the contact lists and evaluate the forces
    /// at @p start_time (collective).
    void
    initialize(const double start_time = 0);

    /// Rebuild the contact lists now (migration, sorting, ghosts), keeping
    /// the forces of the last evaluation (collective).
    void
    rebuild();

    /// Advance by one step of size @p dt.
    void
    step(const double dt);

    double
    time() const
    {
      return current_time;
    }

    unsigned long
    n_steps() const
    {
      return steps;
    }

    /// Set the count of removed particles (restart).
    void
    set_n_lost(const unsigned long n)
    {
      lost_particles = n;
    }

    /// Particles removed because they left the domain.

    unsigned long
    n_lost() const
    {
      return lost_particles;
    }

    const ContactDetection<dim> &
    contact_detection() const
    {
      return *detection;
    }

    const ContactProperties &
    contact_properties() const
    {
      return properties;
    }

    const DEMSolverSettings<dim> &
    get_settings() const
    {
      return settings;
    }

    /// Energies, momenta and contact counts now, summed over all ranks
    /// (collective).
    DEMStatistics<dim>
    statistics() const;

    const DomainDecomposition<dim> &
    decomposition() const
    {
      return *domain;
    }

    MPI_Comm
    communicator() const
    {
      return comm;
    }

    /// Contact records of the owned particles, as of the last rebuild().
    const ContactRecords<dim> &
    contact_records() const
    {
      return records;
    }

    /// Springs of the current lists as records of the owned particles (for
    /// checkpoints).
    ContactRecords<dim>
    current_records() const;

    /// Replace the records (restart): used by the next rebuild().
    void
    set_records(const ContactRecords<dim> &records);

    /**
     * Write the owned particles (complete state, forces included, the
     * positions of the last neighbour-list build) with the springs of the
     * current lists, binary (ParticleSerialization). Nothing is rebuilt: a
     * run that writes checkpoints takes the same steps as one that does not.
     */
    void
    write_particles(std::ostream &out) const;

    /// Append particles written by write_particles() from @p bytes; throws
    /// std::runtime_error for data that is cut short or damaged (a material
    /// index the scene does not have, a non-finite state).
    void
    read_particles(const std::string &bytes);

    /// Whether load sources are attached (add_load_source()).
    bool
    has_load_sources() const
    {
      return !load_sources.empty();
    }

    /**
     * Write what the load sources added to each owned particle at the last
     * force evaluation, as records (id, force, torque), binary. The forces
     * write_particles() stores include it; a checkpoint needs it apart so
     * that refresh_external_loads() after a restart takes off the same load
     * the interrupted run would.
     */
    void
    write_external_loads(std::ostream &out) const;

    /// Take the external loads of the particles owned here from records of
    /// write_external_loads() (of any rank; the others are skipped); call
    /// after resume(). Throws std::runtime_error for damaged data.
    void
    read_external_loads(const std::string &bytes);

    /**
     * Continue from read particles at @p time after @p step steps and
     * @p builds list builds, the last at @p build_time. With the ranks'
     * boxes @p cuts of a checkpoint written on the same number of ranks, the
     * lists are built again from the particles' positions at the last build
     * and the walls there, as the interrupted run built them, and the run
     * continues bit for bit; without (another number of ranks) the
     * particles are redistributed and the lists built from the present
     * positions (collective).
     */
    void
    resume(const double                                time,
           const unsigned long                         step,
           const unsigned long                         builds,
           const double                                build_time,
           const std::array<std::vector<double>, dim> *cuts);

    /// Time of the last neighbour-list build [s].
    double
    last_build_time() const
    {
      return build_time;
    }

    /// Set the time (restart) and move the walls there.
    void
    set_time(const double t, const unsigned long step);

    /// Number of contacts (overlap > 0) of each owned particle.
    std::vector<unsigned int>
    contacts_per_particle() const;

    /// Force the particles exert on each wall in the last evaluation [N].
    const std::vector<Tensor<1, dim>> &
    wall_forces() const
    {
      return wall_force;
    }

    /// Time the parts of a step (contact detection, forces, integration).
    void
    set_timer(SectionTimer &timer);

    /// Bytes held by the particles, the lists and the bins.
    std::size_t
    memory_consumption() const;

  private:
    template <bool tangential, RollingResistanceModel rolling, bool cohesion>
    void
    compute_contact_forces(const double dt);

    void
    evaluate_forces(const double dt);

    void
    build_lists();

    /// The contact detection for the present particles: skin from the
    /// settings or 0.2 R_max (over all ranks), springs if there is friction.
    void
    create_detection();

    /// Stop all ranks with a SimulationError if one of them found a problem.
    void
    check_forces();

    const ContactProperties                   properties;
    DEMSolverSettings<dim>                    settings;
    ParticleStore<dim>                        store;
    std::vector<std::unique_ptr<Wall<dim>>>   wall_list;
    MPI_Comm                                  comm;
    std::unique_ptr<DomainDecomposition<dim>> domain;
    ParticleExchange<dim>                     exchange;
    ContactRecords<dim>                       records;
    /// Positions at the last build of particles read from a checkpoint
    /// (indexed like the owned particles), until resume().
    std::vector<Point<dim>>                restored_references;
    bool                                   keep_records = false;
    std::unique_ptr<ContactDetection<dim>> detection;
    /// scratch space of the batched contact kernel
    std::unique_ptr<PairBatchLoads<dim>> batch_loads =
      std::make_unique<PairBatchLoads<dim>>();
    std::vector<ParticleLoadSource<dim> *> load_sources;
    std::vector<RigidBodyLoad<dim>>        external_loads;
    std::vector<Tensor<1, dim>>            wall_force;
    SectionTimer                          *timer = nullptr;

    double        current_time   = 0;
    double        build_time     = 0;
    unsigned long steps          = 0;
    unsigned long lost_particles = 0;
    bool          initialized    = false;
    bool          tangential     = false;

    // from the last force evaluation
    double       n_pair_contacts      = 0;
    unsigned int n_wall_contacts      = 0;
    double       max_overlap_ratio    = 0;
    ParticleId   max_overlap_particle = 0;
    bool         coincident           = false;
    ParticleId   coincident_ids[2]    = {0, 0};
  };
} // namespace MeltDEM::DEM

#endif
