#ifndef meltdem_coupling_coupled_problem_h
#define meltdem_coupling_coupled_problem_h

#include <meltdem/core/checkpoint.h>
#include <meltdem/core/problem.h>
#include <meltdem/core/section_timer.h>
#include <meltdem/coupling/coupled_scene_data.h>
#include <meltdem/coupling/flow_step_history.h>
#include <meltdem/coupling/fluid_phases.h>
#include <meltdem/coupling/held_loads.h>
#include <meltdem/coupling/lubrication_loads.h>
#include <meltdem/coupling/repulsion_loads.h>
#include <meltdem/coupling/wall_solids.h>
#include <meltdem/dem/dem_problem.h>
#include <meltdem/flow/flow_geometry.h>
#include <meltdem/flow/flow_scene_data.h>
#include <meltdem/flow/navier_stokes_solver.h>
#include <meltdem/flow/obstacle_exchange.h>
#include <meltdem/io/csv.h>
#include <meltdem/io/mesh_frames.h>

#include <deal.II/distributed/tria.h>

#include <array>
#include <functional>
#include <memory>
#include <ostream>
#include <unordered_map>

namespace MeltDEM::Coupling
{
  using namespace dealii;

  /**
   * The DEM inside the flow: particles are the flow's moving obstacles and
   * take its hydrodynamic loads. One flow step t -> t + dt:
   *  1. the owned particles' states at t go to the flow ranks they reach
   *     (Flow::ObstacleExchange);
   *  2. the flow advances with them as obstacles (Brinkman penalisation,
   *     obstacle velocity u_s of the rigid motion at t);
   *  3. each particle's load comes back to its owner: the penalty part, the
   *     displaced fluid's body force (buoyancy) and, with
   *     inner_fluid_inertia, the rate of change of the fluid momentum inside
   *     the particle over the step (Kempe and Froehlich 2012);
   *  4. the DEM advances over [t, t + dt] in n equal sub-steps (n the fewest
   *     not longer than its own time step), holding that load; contacts
   *     stay in the DEM.
   * The coupling owns neither side: it moves states and loads, keyed by
   * particle id, and chooses the sub-steps. See doc/coupling.md.
   */
  template <int dim>
  class CoupledProblem : public Problem
  {
  public:
    CoupledProblem(const CoupledSceneData &data,
                   std::ostream           &log,
                   const MPI_Comm          comm = MPI_COMM_WORLD);

    std::string
    kind() const override
    {
      return "coupled";
    }

    /// The DEM's start and end time, met by shortening the last flow step.
    TimeControl
    time_control() const override;

    void
    start() override;

    double
    time() const override
    {
      return dem.time();
    }

    unsigned long
    step_number() const override
    {
      return step;
    }

    /// Where the proposed step comes from (Problem::time_step_origin()).
    std::string
    time_step_origin() const override
    {
      return "parameter 'Coupled scene/flow time step'";
    }

    /// Coupled scene/flow time step.
    double
    proposed_time_step() const override
    {
      return data.flow_time_step;
    }

    void
    advance(const double dt) override;

    void
    postprocess(const bool final) override;

    /// Every Checkpoint/interval of simulated time, at the end of a flow
    /// step, and after the last step.
    bool
    checkpoint_due(const bool final) override;

    /**
     * One checkpoint of the whole coupled state (collective): the DEM's
     * (particles, contact histories, the held hydrodynamic loads as the DEM
     * applied them), the flow mesh with its velocity and pressure at the
     * last two steps and its time history, and the coupling's (flow steps,
     * FlowStepHistory). On the same
     * ranks the continuation equals the uninterrupted run bit for bit.
     */
    void
    save() override;

    void
    finish() override;

    /// The hydrodynamic loads of the last flow step on this rank's owned
    /// particles, keyed like owned_ids() (for tests).
    const std::vector<RigidBodyLoad<dim>> &
    last_loads() const
    {
      return loads;
    }

    const std::vector<BodyId> &
    owned_ids() const
    {
      return ids;
    }

    const DEM::DEMProblem<dim> &
    dem_problem() const
    {
      return dem;
    }

    const Flow::NavierStokesSolver<dim, 2> &
    flow_solver() const
    {
      return flow;
    }

  private:
    const CoupledSceneData                    data;
    std::ostream                             &log;
    MPI_Comm                                  comm;
    bool                                      root;
    DEM::DEMProblem<dim>                      dem;
    Flow::FlowSceneData                       flow_scene;
    parallel::distributed::Triangulation<dim> mesh;
    std::unique_ptr<Flow::FlowGeometry<dim>>  geometry;
    Flow::NavierStokesSolver<dim, 2>          flow;
    Flow::ObstacleExchange<dim>               exchange;
    std::unique_ptr<LubricationLoads<dim>>    lubrication;
    std::unique_ptr<RepulsionLoads<dim>>      repulsion;
    std::unique_ptr<HeldLoads<dim>>           held;
    /// with "Coupled scene/walls in the flow": the DEM's walls as the
    /// flow's solids, at the end of the flow step
    std::unique_ptr<WallSolids<dim>> wall_solids;
    /// with "Coupled scene/Two phase": the liquid's level set and the
    /// flow's material from it
    std::unique_ptr<FluidPhases<dim>> phases;
    /// per owned particle: the mean fluid density inside its mask at the
    /// last flow step [kg/m^3] (two phases; one phase: Flow/density)
    std::vector<double> mask_density;
    /// the level-set sub-steps per flow step last reported
    unsigned int level_set_substeps = 1;
    double       virtual_mass       = 0;
    /// per particle id: velocities, force and damping mass of the last
    /// flow steps
    FlowStepHistory<dim> history;
    /// the largest damping mass D / (rho_f V) of the last flow step (all
    /// ranks)
    double largest_damping = 0;
    /// the largest |F_h| / (m |g|) of the last flow step's hydrodynamic
    /// loads (all ranks; 0 without gravity)
    double largest_load_ratio = 0;
    /// the largest damping mass the log has reported
    double largest_reported = 0;
    /// |Omega| of the flow mesh [m^dim]
    double domain_volume = 0;
    /// sum of rho_f V v over the owned particles at the last flow step
    /// (the fluid the obstacles carried inside them) [kg m/s]
    Tensor<1, dim> inner_fluid_momentum;
    /// sum of D (v^n - v^{n-1}) over the owned particles, measured in the
    /// step from t^n: the momentum the damping mass kept from them over
    /// [t^{n-1}, t^n] without the fluid's giving it [kg m/s]
    Tensor<1, dim> damping_withheld;
    /// the largest |v| dt / h of the particles entering the last flow step
    double obstacle_courant = 0;
    /// whether the log has warned of an obstacle Courant number above 1
    bool                courant_reported = false;
    IO::CSVWriter       csv;
    IO::MeshFrames<dim> frames;
    SectionTimer        timer;
    std::string         checkpoints;
    OutputClock         checkpoint_clock;
    bool                restarted       = false;
    unsigned long       step            = 0;
    unsigned int        last_substeps   = 0;
    unsigned int        last_iterations = 0;
    double              last_dt         = 0;
    std::vector<BodyId> ids;
    /// per periodic image among the last flow step's obstacles (after the
    /// owned particles) the index of its particle
    std::vector<unsigned int>       image_origin;
    std::vector<RigidBodyLoad<dim>> loads;
    /// Refinement that follows the particles: levels above the uniform
    /// mesh, the band's half width [m], the largest distance a particle
    /// may have moved since the last adaptation [m], the particles then.
    unsigned int  particle_levels   = 0;
    double        refinement_margin = 0;
    double        travel            = 0;
    unsigned long adapted_particles = 0;
    unsigned long mesh_changes      = 0;
    /// the particle levels of the checkpoint restarted from
    unsigned int restored_levels = 0;

    /// The uniform mesh's cell size [m] (before the particle levels).
    double
    uniform_cell_size() const;

    /// Gap relief: the flow's walls as relief walls, each checked to carry
    /// a DEM wall (constructor).
    void
    set_up_gap_relief();

    /// Gap relief: the distance, and a note on contacts shorter than a few
    /// flow steps (start()).
    void
    describe_gap_relief();

    /// With gap relief: stop unless a DEM wall lies on the flow's wall
    /// @p id (box face), which then alone keeps particles off it.
    void
    check_dem_wall_on_face(const types::boundary_id id) const;

    /// How far beyond a body's sphere its gap relief reaches [m]: relief
    /// distance plus mask band (0 without relief). The exchange and the
    /// periodic images extend that far, so that every rank knows the
    /// partners of the bodies in its cells.
    double
    relief_reach() const;

    /// With 'cells per diameter' > 0: the particle levels and the band's
    /// width from the smallest particle, checked against a restart's
    /// (collective; start()).
    void
    setup_particle_refinement();

    /**
     * Refinement that follows the particles (collective): flag the cells
     * within refinement_margin of a particle's surface towards
     * particle_levels above the uniform mesh, the others back to it, and
     * change the mesh, pass by pass; with @p transfer the flow state is
     * interpolated and the cells are stored as a restart would store them
     * (bit for bit continuation). Returns whether the mesh changed.
     */
    bool
    adapt_mesh(const bool transfer);

    /// The owned particles as rigid-body states (ids into @ref ids).
    std::vector<RigidBodyState<dim>>
    owned_states();

    /// The fluid momentum inside the masks of this step at the flow's
    /// earlier levels t^n, t^{n-1} and the step's BDF coefficients: the
    /// inner fluid's rate (c0 I^{n+1} - c1 I^n + c2 I^{n-1}) / dt.
    struct InnerMomentumLevels
    {
      std::vector<Flow::PartialLoad<dim>> at_n, at_n1;
      double                              c0 = 1, c1 = 1, c2 = 0;
      bool                                bdf2 = false;
    };

    /**
     * The loads on the owned particles (in the order of @ref ids) from the
     * flow ranks' shares @p partial at the end of a step of @p dt [s]:
     * summed on the owners, with the inner fluid's rate of momentum (with
     * inner_fluid_inertia; @p partial holds I^{n+1}) and, in 2D, times the
     * disk thickness (collective). Sets @ref mask_density.
     */
    std::vector<RigidBodyLoad<dim>>
    particle_loads(std::vector<Flow::PartialLoad<dim>> partial,
                   const InnerMomentumLevels          &inner,
                   const double                        dt);

    /**
     * The start-up probe (collective, within a prepared flow step): solve
     * the step once with every body's velocity raised by g dt and return
     * the particles' loads, then set the obstacles back to @p states (the
     * owned particles, then their periodic images). The
     * difference to the loads of the true solve is the fluid's response to
     * the particles' velocity, which the damping mass otherwise measures
     * only from two flow steps (FlowStepHistory::response_damping_mass()).
     */
    std::vector<RigidBodyLoad<dim>>
    probe_loads(const std::vector<RigidBodyState<dim>> &states,
                const InnerMomentumLevels              &inner,
                const double                            dt);

    /// Stop with a message if a particle is smaller than the flow's mask
    /// width (collective).
    void
    check_resolution() const;

    /// The smallest radius of all particles (collective; inf without any).
    double
    smallest_radius() const;

    void
    write_frame();

    /// With lubrication: its ranges from the finest cell (the pairs' capped
    /// at the ghosts' reach) and the smallest gap the DEM step @p dem_dt
    /// allows, set and printed (collective; start()).
    void
    describe_lubrication(const double dem_dt);

    /// With a repulsion: its range from the finest cell, checked against the
    /// DEM's skin and step @p dem_dt, and printed (collective; start()).
    void
    describe_repulsion(const double dem_dt);

    /// Continue from the checkpoint of @p reader: the DEM, the flow (on the
    /// mesh already loaded) and the coupling's state (constructor).
    void
    load_checkpoint(CheckpointReader &reader);
  };

  /// Build the coupled problem of @p data and run it (@p before_output once
  /// every input is known to be good).
  template <int dim>
  void
  run_coupled_scene(const CoupledSceneData      &data,
                    std::ostream                &log,
                    const MPI_Comm               comm,
                    const std::function<void()> &before_output);
} // namespace MeltDEM::Coupling

#endif
