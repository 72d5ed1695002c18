#ifndef meltdem_flow_flow_problem_h
#define meltdem_flow_flow_problem_h

#include <meltdem/core/problem.h>
#include <meltdem/core/section_timer.h>
#include <meltdem/flow/flow_geometry.h>
#include <meltdem/flow/flow_scene_data.h>
#include <meltdem/flow/navier_stokes_solver.h>
#include <meltdem/flow/obstacle_exchange.h>
#include <meltdem/io/csv.h>
#include <meltdem/io/mesh_frames.h>
#include <meltdem/level_set/level_set_solver.h>

#include <deal.II/base/mpi.h>

#include <functional>
#include <memory>
#include <ostream>

namespace MeltDEM::Flow
{
  /**
   * The flow problem of a scene (FlowSceneData): the geometry and its mesh
   * (refined towards the obstacles), the Navier-Stokes solver with the
   * scene's boundary conditions, gravity and an optional static drop, the
   * obstacles (fixed, or moving with prescribed velocities and the mesh
   * following them), and its outputs: statistics.csv (time, step, dt,
   * Courant number, kinetic energy, divergence, iterations), forces.csv (per
   * body: force, torque, coefficients; a pressure difference) and VTU/PVTU
   * frames with a PVD series. Every input check happens in the constructor,
   * before anything is written; with Checkpoint/restart the constructor
   * reads the latest checkpoint (mesh, flow state, time history, obstacle
   * positions).
   *
   * Stepped from outside (see Problem): each advance() first moves the
   * obstacles over the last step and adapts the mesh when due, then takes
   * the BDF2 step. The steady modes solve once (solve_steady()).
   */
  template <int dim, int degree>
  class FlowProblem : public Problem
  {
  public:
    FlowProblem(const FlowSceneData &data,
                std::ostream        &log,
                const MPI_Comm       comm);

    std::string
    kind() const override
    {
      return "flow";
    }

    /// 0 to the end time, the last step shortened to end on it.
    TimeControl
    time_control() const override;

    void
    start() override;

    double
    time() const override
    {
      return solver.time();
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
      return "parameter 'Flow scene/Time/time step' (0: from the Courant number, the mesh and the velocity scale)";
    }

    /// The given time step, else the Courant step (at rest: from the
    /// boundary speed, or a hundredth of the run).
    double
    proposed_time_step() const override;

    void
    advance(const double dt) override;

    void
    postprocess(const bool final) override;

    bool
    checkpoint_due(const bool final) override;

    void
    save() override;

    void
    finish() override;

    /// Whether the scene is steady (Flow scene/Time/mode).
    bool
    is_steady() const
    {
      return data.mode != "transient";
    }

    /// The steady modes: one solve, its statistics, forces and frame.
    void
    solve_steady();

    NavierStokesSolver<dim, degree> &
    flow_solver()
    {
      return solver;
    }

  private:
    const FlowSceneData                               data;
    std::ostream                                     &log;
    const MPI_Comm                                    comm;
    const bool                                        root;
    const FlowGeometry<dim>                           geometry;
    parallel::distributed::Triangulation<dim>         mesh;
    std::vector<RigidBodyState<dim>>                  obstacles;
    NavierStokesSolver<dim, degree>                   solver;
    std::unique_ptr<LevelSet::LevelSetSolver<dim, 2>> drop;
    std::string                                       checkpoints;
    bool                                              restarted = false;

    unsigned long  step = 0, mesh_changes = 0;
    double         last_dt = 0;
    SolverInfo     last_info;
    FlowStatistics last_statistics;

    IO::CSVWriter            forces, statistics;
    IO::MeshFrames<dim>      frames;
    OutputClock              checkpoint_clock;
    SectionTimer             timer;
    std::vector<std::string> force_columns;
    ObstacleExchange<dim>    exchange;
    /// per periodic image after this rank's obstacles the index of its
    /// obstacle (set_obstacles())
    std::vector<unsigned int> image_origin;

    /// Boundary conditions and body force (gravity, the drop's @p capillary
    /// force if any) on the solver, before its setup.
    void
    configure_solver(const std::shared_ptr<Function<dim>> &capillary);

    /// The obstacles to the solvers of the ranks whose cells they reach.
    void
    set_obstacles();

    /// Force and torque on every obstacle, on rank 0 (zero elsewhere).
    std::vector<RigidBodyLoad<dim>>
    obstacle_loads_on_root();

    /// Move the obstacles over the last step (prescribed motion) and adapt
    /// the mesh to them when due.
    void
    follow_obstacles();

    void
    write_forces(const double time);

    void
    write_frame(const double time);
  };

  /**
   * The flow scene's driver: build the problem (every check), call
   * @p before_output (if set), then solve it (steady) or run it to the end
   * time (run_time_loop()), in the velocity degree of the parameters.
   */
  template <int dim>
  void
  run_flow_scene(const FlowSceneData         &data,
                 std::ostream                &log,
                 const MPI_Comm               comm,
                 const std::function<void()> &before_output = {});
} // namespace MeltDEM::Flow

#endif
