#ifndef meltdem_two_phase_two_phase_problem_h
#define meltdem_two_phase_two_phase_problem_h

#include <meltdem/core/problem.h>
#include <meltdem/core/section_timer.h>
#include <meltdem/flow/navier_stokes_solver.h>
#include <meltdem/io/csv.h>
#include <meltdem/io/mesh_frames.h>
#include <meltdem/level_set/level_set_solver.h>
#include <meltdem/two_phase/two_phase_material.h>
#include <meltdem/two_phase/two_phase_scene_data.h>

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria.h>

#include <chrono>
#include <functional>
#include <memory>
#include <ostream>
#include <set>

namespace MeltDEM::TwoPhase
{
  /**
   * The two-phase problem of a scene (TwoPhaseSceneData): incompressible
   * Navier-Stokes (Q2/Q1) with density and viscosity from a conservative
   * level set (Q1 or Q2), surface tension (continuum surface force) and
   * gravity, in a box with no-slip, free-slip and outflow faces, the mesh
   * following the interface. Each step advects the level set with the flow
   * velocity (extrapolated to the end of the step), reinitialises it,
   * recomputes the curvature, then advances the flow (BDF2) with the new
   * material and forces. Outputs statistics.csv (volume, centroid, mean
   * velocity, circularity or sphericity, kinetic energy, iterations),
   * result.csv (extremes of circularity and rise velocity with their times,
   * the final centroid) and VTU frames. Every input check happens in the
   * constructor; with Checkpoint/restart it reads the latest checkpoint.
   */
  template <int dim, int ls_degree>
  class TwoPhaseProblem : public Problem
  {
  public:
    TwoPhaseProblem(const TwoPhaseSceneData &data,
                    std::ostream            &log,
                    const MPI_Comm           comm);

    std::string
    kind() const override
    {
      return "two phase";
    }

    /// 0 to the end time, the steps spread evenly over what is left.
    TimeControl
    time_control() const override;

    void
    start() override;

    double
    time() const override
    {
      return flow.time();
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
      return "parameter 'Two phase scene/Time/time step' (0: from the Courant number, the capillary limit and the mesh)";
    }

    /// The given step, else the smallest of the flow's and the level set's
    /// Courant steps, the capillary limit and 1.2 times the last step.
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

  private:
    const TwoPhaseSceneData                           data;
    const Flow::NavierStokesData                      flow_data;
    std::ostream                                     &log;
    const MPI_Comm                                    comm;
    const bool                                        root;
    std::unique_ptr<Function<dim>>                    shape;
    Tensor<1, dim>                                    gravity, up;
    Point<dim>                                        lower, upper;
    std::vector<Point<dim>>                           pressure_points;
    std::vector<unsigned int>                         cells;
    parallel::distributed::Triangulation<dim>         mesh;
    Flow::NavierStokesSolver<dim, 2>                  flow;
    LevelSet::LevelSetSolver<dim, ls_degree>          level_set;
    std::shared_ptr<TwoPhaseMaterial<dim, ls_degree>> material;
    std::string                                       checkpoints;
    bool                                              restarted = false;

    double volume_0 = 0, box_volume = 1, dt_capillary = 0, spacing = 0;
    /// extremes over the run (result.csv)
    double min_circularity = 2, t_min_circularity = 0, max_rise = -1e300,
           t_max_rise  = 0;
    unsigned long step = 0, mesh_changes = 0;
    double        last_dt = 0;
    /// whether the flow's previous velocity extrapolates the level set's
    /// advecting velocity (not after a mesh change)
    bool             have_old = false;
    Flow::SolverInfo last_info;

    IO::CSVWriter                         statistics;
    IO::MeshFrames<dim>                   frames;
    OutputClock                           checkpoint_clock;
    SectionTimer                          timer;
    std::chrono::steady_clock::time_point wall_start;

    /// The level set's curvature (with surface tension) and the flow's
    /// coefficients from the present level set.
    void
    update_material();

    double
    circularity(const LevelSet::PhaseStatistics<dim> &s) const;

    void
    add_statistics();

    void
    write_frame();

    /// Store the mesh's cells as a restart would load them (save and load
    /// through the scene's directory): after every mesh change and after
    /// the initial refinement, so that a restart continues bit for bit
    /// (the partition of a mesh refined in place differs from a loaded
    /// one's on two ranks, and with it the order of the sums).
    void
    rebuild_mesh();
  };

  /// The two-phase scene's driver: build the problem, call @p before_output
  /// (if set), run it (run_time_loop()) in the level-set degree of the
  /// parameters.
  template <int dim>
  void
  run_two_phase_scene(const TwoPhaseSceneData     &data,
                      std::ostream                &log,
                      const MPI_Comm               comm,
                      const std::function<void()> &before_output = {});
} // namespace MeltDEM::TwoPhase

#endif
