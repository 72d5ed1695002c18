#ifndef meltdem_flow_navier_stokes_solver_h
#define meltdem_flow_navier_stokes_solver_h

#include <meltdem/flow/hydrodynamic_loads.h>
#include <meltdem/flow/material_field.h>
#include <meltdem/flow/navier_stokes_data.h>
#include <meltdem/flow/obstacles.h>

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/la_parallel_block_vector.h>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <utility>

namespace MeltDEM::Flow
{
  /// What one linear solve took.
  struct SolverInfo
  {
    unsigned int iterations = 0;
    double       residual   = 0; ///< final residual relative to the initial
    unsigned int nonlinear_steps = 0; ///< Newton steps (Navier-Stokes)
    /// Residual norm of the start vector (the guess): in a Newton step the
    /// nonlinear residual of the state it starts from.
    double initial_residual = 0;
  };

  /// Integral quantities of the flow state.
  struct FlowStatistics
  {
    double time           = 0; ///< t [s]
    double kinetic_energy = 0; ///< 1/2 int rho |u|^2 [J] (3D; J/m in 2D)
    /// int 2 mu eps(u) : eps(u) dx, the rate at which viscosity turns the
    /// flow's energy into heat [W] (3D; W/m in 2D): with the kinetic
    /// energy it gives an oscillation's energy budget
    double viscous_dissipation = 0;
    /// int f . u dx, the power of the material field's force f (surface
    /// tension and gravity of a two-phase flow) on the flow [W] (3D; W/m in
    /// 2D): what the force gives the kinetic energy, to compare with the
    /// loss of the surface's and the height's energy
    double force_power   = 0;
    double divergence_l2 = 0; ///< ||div u||_L2
    double max_velocity  = 0; ///< max |u| at the quadrature points [m/s]
    /// (1/|Omega|) int u over the whole domain, obstacles included [m/s]:
    /// the superficial velocity (flow rate per area) of a periodic box
    std::array<double, 3> mean_velocity = {{0, 0, 0}};
  };

  /// The time-integration state of a flow besides its vectors (checkpoints).
  struct FlowTimeHistory
  {
    double time     = 0;     ///< of the committed state [s]
    double last_dt  = 0;     ///< the step that led to it [s]
    bool   have_old = false; ///< whether the state before it is kept (BDF2)
  };

  /**
   * Incompressible Navier-Stokes flow with immersed rigid obstacles by
   * Brinkman volume penalisation, on a distributed p4est mesh, Taylor-Hood
   * Q_k / Q_{k-1}, every operator matrix-free:
   *   rho (du/dt + (u . grad) u) + sigma u - div(2 mu eps(u)) + grad p = f,
   *   div u = 0
   * (or mu Laplace u for constant viscosity,
   * NavierStokesData::symmetric_gradient), with sigma(x) = rho chi(x) / eta
   * and the obstacle velocity u_s entering the right-hand side as
   * rho chi u_s / eta (both implicit, so a stiff penalty limits only the
   * conditioning). Steady Stokes (solve()), steady Navier-Stokes by damped
   * Newton (solve_navier_stokes()) or BDF2 in time (advance(), or its three
   * parts prepare_step(), solve_step(), commit_step()).
   *
   * The pieces, each a class of its own (source/flow/): the spaces,
   * constraints and multigrid hierarchy (FlowDiscretization), coefficients
   * at the quadrature points (CellCoefficients), the saddle-point operator
   * and its point kernels (SaddlePointOperator), the block preconditioner
   * (BlockPreconditioner: a geometric multigrid V-cycle for the velocity,
   * mu M_p^{-1} plus an AMG cycle of -div(sigma^{-1} grad) for the Schur
   * complement), the obstacle loads (LoadIntegrator), the transfer of the
   * state over a mesh change (FlowMeshTransfer) and the statistics, probes
   * and boundary forces (Postprocessors). Boundaries are prescribed velocity
   * (set_dirichlet()), free slip (set_free_slip()) or periodic
   * (set_periodic()); the others are do-nothing (traction-free) outflows.
   * Without an outflow the pressure is fixed by a zero mean.
   *
   * Loads: obstacle_partial_loads() integrates this rank's share of each
   * obstacle's load (see PartialLoad); obstacle_loads() completes them over
   * the ranks. On a body-fitted Dirichlet boundary, the force is the
   * residual (volume) form F . e = - R(u_h, p_h; v_e), v_e the velocity
   * test functions of the boundary's degrees of freedom in direction e.
   *
   * The setters of boundary conditions, body force and a point-wise material
   * take effect in setup() and refuse a call after it (std::logic_error).
   */
  template <int dim, int degree>
  class NavierStokesSolver
  {
  public:
    NavierStokesSolver(const parallel::distributed::Triangulation<dim> &mesh,
                       const NavierStokesData                          &data);
    ~NavierStokesSolver();

    /// A prescribed velocity on boundary @p id (before setup()); its time
    /// is set to the end of each step.
    void
    set_dirichlet(const types::boundary_id              id,
                  const std::shared_ptr<Function<dim>> &velocity);

    /**
     * Density and viscosity varying in space (before setup(); default: the
     * constants of NavierStokesData). Evaluated at the quadrature points of
     * the mesh and of every multigrid level: rho enters the time
     * derivative, convection, penalty and kinetic energy, mu the viscous
     * term (use NavierStokesData::symmetric_gradient = true for a varying
     * mu) and the Schur-complement preconditioner (pressure mass weighted by
     * 1/mu).
     */
    void
    set_material(const MaterialFunction<dim> &material);

    /**
     * Density, viscosity and a force per volume from a field on the mesh
     * (a level set; replaces set_material()): before setup(), or after it
     * followed by update_material().
     */
    void
    set_material_field(const std::shared_ptr<MaterialField<dim>> &field);

    /// Re-evaluate the material field now (after setup(), and after every
    /// mesh change once the field lives on the new mesh).
    void
    update_material();

    /// Free slip u . n = 0, zero tangential traction, on boundary @p id
    /// (before setup()): plane boundaries normal to a coordinate axis.
    void
    set_free_slip(const types::boundary_id id);

    /**
     * Periodic boundaries @p lower and @p upper, opposite in @p direction
     * (before setup()). The mesh must have been made periodic for the same
     * pair (GridTools::collect_periodic_faces, Triangulation::add_periodicity)
     * before it was refined.
     */
    void
    set_periodic(const types::boundary_id lower,
                 const types::boundary_id upper,
                 const unsigned int       direction);

    /// Force per volume f [N/m^3] (dim components; before setup()); its
    /// time is set to the end of each step.
    void
    set_body_force(const std::shared_ptr<Function<dim>> &force);

    /// Degrees of freedom, constraints, matrix-free data, multigrid.
    void
    setup();

    /**
     * The obstacles (also after setup(); the coefficients are re-evaluated
     * now). A scene whose ranks all know all obstacles passes all of them;
     * a coupled run passes each rank those whose band reaches its cells.
     */
    void
    set_obstacles(const std::vector<RigidBodyState<dim>> &states);

    /**
     * Solids with a prescribed motion, penalised like the obstacles
     * (ObstacleSet::set_solids(); not owned). They are read whenever the
     * coefficients are evaluated (set_obstacles(), mesh changes): move them
     * to the end of the step before set_obstacles().
     */
    void
    set_solids(const std::vector<const SolidRegion<dim> *> &solids);

    /**
     * Gap relief (ObstacleSet): the masks keep a fluid gap of @p cells
     * times the smallest cell open to each other and to @p walls (before
     * set_obstacles(); 0: none).
     */
    void
    set_gap_relief(
      const double                                              cells,
      const std::vector<typename ObstacleSet<dim>::ReliefWall> &walls);

    /// Solve for the steady Stokes state.
    SolverInfo
    solve();

    /**
     * Steady Navier-Stokes by Newton's method from the Stokes solution,
     * damped by a pseudo-time relaxation rho r (u - u_k) with
     * r = NavierStokesData::newton_relaxation max|u| / L (it keeps the
     * Stokes multigrid, which ignores convection, a good preconditioner and
     * leaves the steady state unchanged), inexact linear solves
     * (NavierStokesData::newton_linear_reduction); converged when the
     * nonlinear residual fell by @p tolerance from the Stokes state's (or
     * the velocity changes by less than @p tolerance relative); throws
     * SimulationError after @p max_steps.
     */
    SolverInfo
    solve_navier_stokes(const unsigned int max_steps = 50,
                        const double       tolerance = 1e-9);

    /**
     * Time-dependent Navier-Stokes: the state at t0 (after setup(); the
     * pressure starts at zero). Without it the flow starts at rest at t = 0.
     */
    void
    set_initial_velocity(const Function<dim> &velocity, const double t0 = 0);

    /**
     * One step t -> t + dt of the incompressible Navier-Stokes equations,
     * BDF2 in time (BDF1 for the first step; variable-step coefficients
     * when dt changes):
     *   rho (c0 u^{n+1} - c1 u^n + c2 u^{n-1}) / dt + rho (u* . grad) u^{n+1}
     *   + sigma u^{n+1} - div(mu grad u^{n+1}) + grad p^{n+1} = f(t^{n+1})
     * with c0 = (1 + 2w)/(1 + w), c1 = 1 + w, c2 = w^2/(1 + w), w = dt/dt_old
     * (3/2, 2, 1/2 for a constant step) and u* = (1 + w) u^n - w u^{n-1}:
     * the linearly extrapolated (semi-implicit) convection, second order,
     * one linear solve per step. The term rho c0/dt joins the penalty in the
     * velocity block (and its multigrid) and the Cahouet-Chabard-like Schur
     * preconditioner. Dirichlet values and the body force are evaluated at
     * t^{n+1} (Function::set_time). Only the convecting velocity is
     * extrapolated, the convected one is implicit: there is no explicit
     * convective stability limit, but accuracy and the preconditioner (which
     * ignores convection) favour Courant numbers near 1
     * (courant_time_step()). The same as prepare_step(), solve_step(),
     * commit_step().
     */
    SolverInfo
    advance(const double dt);

    /**
     * The first part of a step t -> t + dt: the BDF2 coefficients, the
     * extrapolated convecting velocity and the earlier states' momentum,
     * from the committed states; boundary values and body force at t + dt.
     * The committed state is not changed.
     */
    void
    prepare_step(const double dt);

    /**
     * Solve the prepared step for the present obstacles and material into
     * the trial state (trial_solution()). May be repeated, e.g. after
     * set_obstacles() with updated obstacle states (an iterated coupling);
     * a repeated solve starts from the last trial state.
     */
    SolverInfo
    solve_step();

    /// Make the trial state the committed one at t + dt (the step's end).
    void
    commit_step();

    /// Whether a step was prepared and not yet committed.
    bool
    step_in_progress() const;

    /// The state of the last solve_step() of the step in progress.
    const LinearAlgebra::distributed::BlockVector<double> &
    trial_solution() const;

    /**
     * Adaptive meshes: call prepare_mesh_change() after flagging cells and
     * before Triangulation::execute_coarsening_and_refinement(), then
     * finish_mesh_change(). The velocity (with the previous step's, for
     * BDF2), the pressure, the time and the step history carry over
     * (interpolation; exact under refinement); DoFs, constraints and
     * multigrid are rebuilt. The coefficients are evaluated again by the
     * next solve or update_material() (a material field may need its own
     * mesh change first); statistics and loads need them.
     */
    void
    prepare_mesh_change();
    void
    finish_mesh_change();

    /// The history a checkpoint stores beside the vectors.
    FlowTimeHistory
    time_history() const;

    /**
     * Checkpoints: attach the committed state (velocity, pressure) and the
     * previous velocity (BDF2) to the mesh, so that the next
     * Triangulation::save() writes them (collective; no step in progress).
     */
    void
    prepare_serialization();

    /**
     * After Triangulation::load() of a mesh saved after
     * prepare_serialization() (the coarse mesh and periodicity made as for
     * the saved one): set up on the loaded mesh and read the state back,
     * with the history @p history of the checkpoint (collective). On the
     * same number of ranks the state is the saved one bit for bit.
     */
    void
    setup_from_serialization(const FlowTimeHistory &history);

    /// Size @p v like solution() (block 0 velocity, block 1 pressure).
    void
    initialize_vector(LinearAlgebra::distributed::BlockVector<double> &v) const;

    /// dst = [A B^T; B 0] src, the saddle-point operator of the committed
    /// state's equation (homogeneous Dirichlet rows; for benchmarks and
    /// checks).
    void
    vmult(LinearAlgebra::distributed::BlockVector<double>       &dst,
          const LinearAlgebra::distributed::BlockVector<double> &src) const;

    /// dst = A src, the momentum block alone (reaction, viscosity and,
    /// after a Navier-Stokes step, convection).
    void
    vmult_momentum(LinearAlgebra::distributed::Vector<double>       &dst,
                   const LinearAlgebra::distributed::Vector<double> &src) const;

    /// dst = B^T src: the pressure (block 1 layout) coupled into the
    /// velocity space (block 0 layout), -int p div v; for benchmarks.
    void
    vmult_pressure_gradient(
      LinearAlgebra::distributed::Vector<double>       &dst,
      const LinearAlgebra::distributed::Vector<double> &src) const;

    /// Time of the committed state [s].
    double
    time() const;

    /// dt = C h_min / (k max |u|) for the Courant number C (k: degree);
    /// infinite for a fluid at rest.
    double
    courant_time_step(const double courant) const;

    /// Kinetic energy, divergence norm and max |u| of the committed state.
    FlowStatistics
    statistics() const;

    /// The penalty time eta [s] of the last step (the automatic rule's
    /// value for that step, or Flow/penalty).
    double
    penalty_time() const;

    /// The obstacles of set_obstacles() (their smoothed indicators).
    const ObstacleSet<dim> &
    obstacle_set() const;

    /// Pressure at @p x (any rank may own it).
    double
    pressure_at(const Point<dim> &x) const;

    /// This rank's share of the load on each obstacle of set_obstacles(),
    /// in its order, for @p state (default: the committed state); no
    /// communication.
    std::vector<PartialLoad<dim>>
    obstacle_partial_loads(const LinearAlgebra::distributed::BlockVector<double>
                             *state = nullptr) const;

    /// Force and torque on each obstacle of set_obstacles(), the same on
    /// every rank (one collective sum for all; every rank must hold the
    /// same obstacles).
    std::vector<RigidBodyLoad<dim>>
    obstacle_loads() const;

    /// Force of the fluid on the Dirichlet boundary @p id (residual form).
    Tensor<1, dim>
    boundary_force(const types::boundary_id id) const;

    const DoFHandler<dim> &
    velocity_dof_handler() const;
    const DoFHandler<dim> &
    pressure_dof_handler() const;
    /// The committed state: block 0 velocity, block 1 pressure (ghosted).
    const LinearAlgebra::distributed::BlockVector<double> &
    solution() const;
    /// The state before the committed one (BDF2; meaningful when
    /// time_history().have_old).
    const LinearAlgebra::distributed::BlockVector<double> &
    previous_solution() const;
    const Mapping<dim> &
    mapping() const;
    /// Smallest cell size h (edge length) of the mesh.
    double
    cell_size() const;

  private:
    class Implementation;
    std::unique_ptr<Implementation> impl;
  };
} // namespace MeltDEM::Flow

#endif
