#include <meltdem/core/atomic_file.h>
#include <meltdem/core/exceptions.h>
#include <meltdem/core/mesh_flags.h>
#include <meltdem/core/mesh_limits.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/core/progress_reporter.h>
#include <meltdem/core/section_timer.h>
#include <meltdem/io/csv.h>
#include <meltdem/level_set/level_set_problem.h>
#include <meltdem/level_set/level_set_solver.h>
#include <meltdem/level_set/shapes.h>

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/data_out.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace MeltDEM::LevelSet
{
  namespace
  {
    template <int dim>
    class SingleVortexVelocity : public Function<dim>
    {
    public:
      explicit SingleVortexVelocity(const double T)
        : Function<dim>(dim)
        , T(T)
      {
      }
      void
      vector_value(const Point<dim> &p, Vector<double> &u) const override
      {
        const double sx = std::sin(M_PI * p[0]), cx = std::cos(M_PI * p[0]);
        const double sy = std::sin(M_PI * p[1]), cy = std::cos(M_PI * p[1]);
        const double f = std::cos(M_PI * this->get_time() / T);
        u              = 0;
        u[0]           = -2 * sx * sx * sy * cy * f;
        u[1]           = 2 * sx * cx * sy * sy * f;
      }

    private:
      const double T;
    };

    template <int dim>
    class RotationVelocity : public Function<dim>
    {
    public:
      RotationVelocity(const Point<dim> &c, const double omega)
        : Function<dim>(dim)
        , c(c)
        , omega(omega)
      {
      }
      void
      vector_value(const Point<dim> &p, Vector<double> &u) const override
      {
        u    = 0;
        u[0] = -omega * (p[1] - c[1]);
        u[1] = omega * (p[0] - c[0]);
      }

    private:
      const Point<dim> c;
      const double     omega;
    };

    template <int dim>
    class UniformVelocity : public Function<dim>
    {
    public:
      explicit UniformVelocity(const Tensor<1, dim> &u)
        : Function<dim>(dim)
        , u(u)
      {
      }
      void
      vector_value(const Point<dim> &, Vector<double> &v) const override
      {
        for (int d = 0; d < dim; ++d)
          v[d] = u[d];
      }

    private:
      const Tensor<1, dim> u;
    };
  } // namespace



  template <int dim, int degree>
  LevelSetProblem<dim, degree>::LevelSetProblem(
    const LevelSetSceneData &scene_data,
    std::ostream            &log,
    const MPI_Comm           comm)
    : data(scene_data)
    , log(log)
    , comm(comm)
    , root(Utilities::MPI::this_mpi_process(comm) == 0)
    , mesh(comm)
    , solver(mesh, data.level_set)
    , checkpoints(data.checkpoint.location(data.directory))
    , frames(data.directory, "level_set", comm)
  {
    const std::string S = "Level set scene/";
    data.level_set.check("Level set");
    const auto positive = [&](const double v, const std::string &name) {
      check_input(v > 0 && std::isfinite(v),
                  "parameter '" + S + name + "'",
                  to_string(v),
                  "a finite number > 0");
    };
    const Point<dim> lower(
      parse_vector<dim>(data.lower, S + "Geometry/lower corner"));
    const Point<dim> upper(
      parse_vector<dim>(data.upper, S + "Geometry/upper corner"));
    const std::vector<unsigned int> cells =
      parse_subdivisions<dim>(data.subdivisions, S + "Geometry/subdivisions");
    for (int d = 0; d < dim; ++d)
      check_input(upper[d] > lower[d],
                  "parameter '" + S + "Geometry/upper corner'",
                  "not above the lower corner",
                  "upper > lower in every direction");
    const Point<dim> centre = parse_point<dim>(data.centre, S + "Shape/centre");
    positive(data.radius, "Shape/radius");
    check_input(data.shape == "disk" || dim == 2,
                "parameter '" + S + "Shape/shape'",
                data.shape + " in 3D",
                "disk (a sphere in 3D); the slotted disk is 2D");
    if (data.shape == "slotted disk")
      {
        positive(data.slot_width, "Shape/slot width");
        positive(data.slot_depth, "Shape/slot depth");
        check_input(data.slot_width < 2 * data.radius &&
                      data.slot_depth < 2 * data.radius,
                    "parameter '" + S + "Shape/slot width'",
                    "a slot wider or deeper than the disk",
                    "width and depth below the diameter");
      }
    check_input(data.velocity != "single vortex" || dim == 2,
                "parameter '" + S + "Velocity/velocity'",
                "single vortex in 3D",
                "rotation or uniform in 3D");
    if (data.velocity == "single vortex")
      positive(data.period, "Velocity/period");
    const Point<dim> rotation_centre =
      parse_point<dim>(data.rotation_centre, S + "Velocity/rotation centre");
    const Tensor<1, dim> uniform =
      parse_vector<dim>(data.uniform_velocity, S + "Velocity/uniform velocity");
    positive(data.end_time, "Time/end time");
    check_input(data.time_step >= 0 && std::isfinite(data.time_step),
                "parameter '" + S + "Time/time step'",
                to_string(data.time_step),
                "0 (from the Courant number) or a step > 0");
    positive(data.courant_number, "Time/Courant number");

    if (data.shape == "disk")
      shape = std::make_unique<BallDistance<dim>>(centre, data.radius);
    else
      shape = std::make_unique<SlottedDiskDistance<dim>>(centre,
                                                         data.radius,
                                                         data.slot_width,
                                                         data.slot_depth);
    if (data.velocity == "single vortex")
      velocity = std::make_unique<SingleVortexVelocity<dim>>(data.period);
    else if (data.velocity == "rotation")
      velocity = std::make_unique<RotationVelocity<dim>>(rotation_centre,
                                                         data.angular_velocity);
    else
      velocity = std::make_unique<UniformVelocity<dim>>(uniform);

    data.checkpoint.check("Checkpoint");
    for (int d = 0; d < dim; ++d)
      box_volume *= upper[d] - lower[d];

    GridGenerator::subdivided_hyper_rectangle(mesh, cells, lower, upper);
    if (data.checkpoint.restart)
      {
        CheckpointReader reader(checkpoints, kind(), dim, comm);
        check_input(reader.get_unsigned("degree") == degree,
                    "checkpoint '" + reader.path() + "'",
                    "written with level-set degree " + reader.get("degree"),
                    "'Level set/degree' of the interrupted run");
        load_mesh(reader, mesh);
        LevelSetHistory history;
        history.time          = reader.get_double("time");
        history.steps         = reader.get_unsigned("solver_steps");
        history.epsilon       = reader.get_double("epsilon");
        history.target_volume = reader.get_double("target_volume");
        solver.setup_from_serialization(history);
        step         = reader.get_unsigned("step");
        mesh_changes = reader.get_unsigned("mesh_changes");
        last_dt      = reader.get_double("last_dt");
        volume_0     = reader.get_double("volume_0");
        restarted    = true;
      }
    else
      {
        check_mesh_memory(mesh.n_global_active_cells() *
                            std::pow(2., dim * data.refinements),
                          dim,
                          "parameter 'Level set scene/Geometry/refinements'",
                          comm);
        mesh.refine_global(data.refinements);
        refine_near_interface(
          mesh,
          *shape,
          data.interface_refinements,
          data.level_set,
          "parameter 'Level set scene/Geometry/interface refinements'");
        solver.setup();
        solver.set_signed_distance(*shape);
        const LevelSetStatistics s0 = solver.statistics();
        check_input(s0.min < 0.5 && s0.max > 0.5,
                    "parameters '" + S + "Shape'",
                    "the initial level set never crosses 1/2 (phi in [" +
                      to_string(s0.min) + ", " + to_string(s0.max) +
                      "]): the shape lies outside the box or covers it",
                    "a shape whose boundary lies inside the box");
        volume_0 = s0.volume;
      }
    check_input(data.radius > solver.epsilon(),
                "parameter '" + S + "Shape/radius'",
                to_string(data.radius) + " m, below the interface width " +
                  to_string(solver.epsilon()) + " m",
                "a radius of several interface widths (refine the mesh)");
  }



  template <int dim, int degree>
  TimeControl
  LevelSetProblem<dim, degree>::time_control() const
  {
    return TimeControl(0, data.end_time, EndTimeRule::spread_evenly);
  }



  template <int dim, int degree>
  void
  LevelSetProblem<dim, degree>::start()
  {
    if (root)
      create_directories(data.directory);
    if (data.checkpoint.interval > 0)
      prepare_output_directory(checkpoints,
                               data.checkpoint.directory.empty() ?
                                 "Level set scene/Output/directory" :
                                 "Checkpoint/directory",
                               comm);
    const double h = solver.cell_size();
    log << "Level set scene (" << dim << "D): " << data.shape << " in "
        << data.velocity << ", " << mesh.n_global_active_cells() << " cells, "
        << solver.dof_handler().n_dofs() << " DoFs (Q" << data.level_set.degree
        << "), h_min " << h << " m, interface "
        << "width eps " << solver.epsilon() << " m, "
        << data.level_set.reinitialization_steps
        << " reinitialisation steps per step\n";
    if (data.radius < 1.5 * solver.cell_size())
      log << "  note: the shape's radius " << data.radius
          << " m spans fewer than three cells: the profile is about as wide "
             "as the shape (phi stays well below 1 inside) and the shape "
             "error is large; raise 'Level set scene/Geometry/refinements' "
             "or 'interface refinements' to resolve it\n";
    if (restarted)
      log << "  restarted from " << checkpoints << " at t = " << solver.time()
          << " s, step " << step << "\n";
    const std::vector<std::string> columns = {"time",
                                              "step",
                                              "dt",
                                              "volume",
                                              "volume_phase_2",
                                              "relative_volume_change",
                                              "min_phi",
                                              "max_phi"};
    if (root)
      {
        if (restarted)
          statistics.resume(data.directory + "/statistics.csv",
                            columns,
                            solver.time());
        else
          statistics.open(data.directory + "/statistics.csv", columns);
      }
    if (restarted)
      frames.resume(solver.time());
    else
      add_statistics();
    checkpoint_clock =
      OutputClock(data.checkpoint.interval, data.checkpoint.interval);
    if (restarted)
      checkpoint_clock.due(solver.time(), last_dt);
    wall_start = std::chrono::steady_clock::now();
  }



  template <int dim, int degree>
  double
  LevelSetProblem<dim, degree>::proposed_time_step() const
  {
    double dt = data.time_step;
    if (dt == 0)
      {
        dt = solver.time_step(*velocity, data.courant_number);
        if (!std::isfinite(dt))
          dt = data.end_time / 100;
      }
    return dt;
  }



  template <int dim, int degree>
  void
  LevelSetProblem<dim, degree>::advance(const double dt)
  {
    {
      SectionTimer::Scope scope(&timer, "advection + reinitialisation");
      solver.advance(dt, *velocity);
    }
    if (data.interface_refinements > 0 &&
        (step + 1) % data.refinement_interval == 0)
      {
        SectionTimer::Scope scope(&timer, "mesh adaptation");
        const std::string   where =
          "parameter 'Level set scene/Geometry/interface refinements' "
          "(adapting the mesh to the moving interface)";
        for (unsigned int pass = 0;
             pass < data.interface_refinements &&
             solver.flag_interface_cells(data.refinements,
                                         data.interface_refinements) &&
             flags_change_mesh(mesh, where);
             ++pass)
          {
            solver.prepare_mesh_change();
            mesh.execute_coarsening_and_refinement();
            solver.finish_mesh_change();
            ++mesh_changes;
          }
      }
    ++step;
    last_dt = dt;
  }



  template <int dim, int degree>
  void
  LevelSetProblem<dim, degree>::add_statistics()
  {
    const LevelSetStatistics s = solver.statistics();
    if (!std::isfinite(s.volume))
      throw SimulationError(
        "at t = " + to_string(s.time) +
        " s the level set became infinite or NaN: lower 'Level set "
        "scene/Time/Courant number' (or the time step) or 'Level "
        "set/reinitialization step'.");
    if (root)
      statistics.add_row({s.time,
                          double(step),
                          last_dt,
                          s.volume,
                          box_volume - s.volume,
                          (s.volume - volume_0) / volume_0,
                          s.min,
                          s.max});
  }



  template <int dim, int degree>
  void
  LevelSetProblem<dim, degree>::write_frame()
  {
    SectionTimer::Scope scope(&timer, "output");
    DataOut<dim>        out;
    out.attach_dof_handler(solver.dof_handler());
    out.add_data_vector(solver.solution(), "phi");
    out.build_patches(solver.mapping(), data.level_set.degree);
    frames.write(out, solver.time());
  }



  template <int dim, int degree>
  void
  LevelSetProblem<dim, degree>::postprocess(const bool final)
  {
    {
      SectionTimer::Scope scope(&timer, "statistics");
      add_statistics();
    }
    if ((data.vtu_interval > 0 && step % data.vtu_interval == 0) || final)
      write_frame();
  }



  template <int dim, int degree>
  bool
  LevelSetProblem<dim, degree>::checkpoint_due(const bool final)
  {
    return data.checkpoint.interval > 0 &&
           (checkpoint_clock.due(solver.time(), last_dt) || final);
  }



  template <int dim, int degree>
  void
  LevelSetProblem<dim, degree>::save()
  {
    SectionTimer::Scope   scope(&timer, "checkpoint");
    CheckpointWriter      writer(checkpoints, step, kind(), dim, comm);
    const LevelSetHistory history = solver.time_history();
    writer.set("time", history.time);
    writer.set("solver_steps", history.steps);
    writer.set("epsilon", history.epsilon);
    writer.set("target_volume", history.target_volume);
    writer.set("step", step);
    writer.set("degree", static_cast<unsigned long>(degree));
    writer.set("mesh_changes", mesh_changes);
    writer.set("last_dt", last_dt);
    writer.set("volume_0", volume_0);
    solver.prepare_serialization();
    save_mesh(writer, mesh);
    writer.commit(data.checkpoint.keep);
  }



  template <int dim, int degree>
  void
  LevelSetProblem<dim, degree>::finish()
  {
    const double seconds = std::chrono::duration<double>(
                             std::chrono::steady_clock::now() - wall_start)
                             .count();
    if (mesh_changes > 0)
      log << mesh_changes << " mesh changes following the interface, "
          << mesh.n_global_active_cells() << " cells at the end\n";
    // the reversed vortex after a period and whole rotations return to
    // the initial shape: the shape error against it
    const LevelSetStatistics s     = solver.statistics();
    const double             error = solver.shape_error(*shape);
    const double             area =
      data.shape == "disk" ?
                    (dim == 2 ? M_PI * data.radius * data.radius :
                                4. / 3. * M_PI * std::pow(data.radius, 3)) :
                    volume_0;
    if (root)
      write_file_atomically(data.directory + "/result.csv",
                            [&](std::ostream &o) {
                              o << "cells,dofs,h_min,epsilon,steps,seconds,"
                                   "relative_volume_change,l1_shape_error,"
                                   "relative_l1_shape_error\n"
                                << mesh.n_global_active_cells() << ','
                                << solver.dof_handler().n_dofs() << ','
                                << solver.cell_size() << ',' << solver.epsilon()
                                << ',' << step << ',' << seconds << ','
                                << (s.volume - volume_0) / volume_0 << ','
                                << error << ',' << error / area << '\n';
                            });
    log << "volume change " << (s.volume - volume_0) / volume_0
        << " (relative), L1 shape error against the initial shape " << error
        << " (" << error / area << " of its size), phi in [" << s.min << ", "
        << s.max << "]\n"
        << "wrote " << data.directory
        << "/statistics.csv, result.csv, level_set.pvd (VTU frames)\n";
    if (data.timer_summary)
      timer.print_summary(log, comm);
    // result.csv is written by rank 0 alone: no rank returns before it is
    // in place, so a caller on any rank may read it
    MPI_Barrier(comm);
  }



  template <int dim>
  void
  run_level_set_scene(const LevelSetSceneData     &data,
                      std::ostream                &log,
                      const MPI_Comm               comm,
                      const std::function<void()> &before_output)
  {
    const auto run = [&](auto degree_constant) {
      constexpr int                degree = decltype(degree_constant)::value;
      LevelSetProblem<dim, degree> problem(data, log, comm);
      check_time_stepping(problem);
      if (before_output)
        before_output();
      run_time_loop(problem, log, data.progress_interval);
    };
    if (data.level_set.degree == 1)
      run(std::integral_constant<int, 1>());
    else
      run(std::integral_constant<int, 2>());
  }



  template class LevelSetProblem<2, 1>;
  template class LevelSetProblem<2, 2>;
  template class LevelSetProblem<3, 1>;
  template class LevelSetProblem<3, 2>;
  template void
  run_level_set_scene<2>(const LevelSetSceneData &,
                         std::ostream &,
                         const MPI_Comm,
                         const std::function<void()> &);
  template void
  run_level_set_scene<3>(const LevelSetSceneData &,
                         std::ostream &,
                         const MPI_Comm,
                         const std::function<void()> &);
} // namespace MeltDEM::LevelSet
