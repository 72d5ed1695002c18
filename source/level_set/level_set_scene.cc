#include <meltdem/core/atomic_file.h>
#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/core/progress_reporter.h>
#include <meltdem/core/section_timer.h>
#include <meltdem/io/csv.h>
#include <meltdem/level_set/level_set_scene.h>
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
  void
  LevelSetSceneData::add_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Level set scene");
    {
      prm.enter_subsection("Geometry");
      prm.add_parameter("lower corner", lower, "Lower corner of the box [m].");
      prm.add_parameter("upper corner", upper, "Upper corner of the box [m].");
      prm.add_parameter("subdivisions",
                        subdivisions,
                        "Coarse cells per direction.");
      prm.add_parameter("refinements",
                        refinements,
                        "Global refinements of the coarse mesh.",
                        Patterns::Integer(0, 12));
      prm.add_parameter(
        "interface refinements",
        interface_refinements,
        "Extra refinement levels where the interface profile "
        "is (nodal phi in (1e-4, 1 - 1e-4)); the interface width "
        "follows the finest cells.",
        Patterns::Integer(0, 8));
      prm.add_parameter("refinement interval",
                        refinement_interval,
                        "With interface refinements: adapt the mesh every "
                        "this many steps (refine ahead, coarsen behind, phi "
                        "interpolated).",
                        Patterns::Integer(1));
      prm.leave_subsection();

      prm.enter_subsection("Shape");
      prm.add_parameter(
        "shape",
        shape,
        "Initial phase 1: disk (a sphere in 3D) or slotted disk "
        "(Zalesak; 2D, the slot opens downwards).",
        Patterns::Selection("disk|slotted disk"));
      prm.add_parameter("centre", centre, "Centre [m].");
      prm.add_parameter("radius", radius, "Radius [m].");
      prm.add_parameter("slot width", slot_width, "Slotted disk: width [m].");
      prm.add_parameter("slot depth",
                        slot_depth,
                        "Slotted disk: depth from the bottom of the disk [m].");
      prm.leave_subsection();

      prm.enter_subsection("Velocity");
      prm.add_parameter(
        "velocity",
        velocity,
        "single vortex (2D: stream function sin^2(pi x) sin^2(pi y) "
        "cos(pi t/T)/pi on the unit square, reversed at T/2), rotation "
        "(rigid, about the z axis through the rotation centre) or uniform.",
        Patterns::Selection("single vortex|rotation|uniform"));
      prm.add_parameter("period", period, "Single vortex: period T [s].");
      prm.add_parameter("rotation centre",
                        rotation_centre,
                        "Rotation: a point of the axis [m].");
      prm.add_parameter("angular velocity",
                        angular_velocity,
                        "Rotation: omega [1/s] (counter-clockwise).");
      prm.add_parameter("uniform velocity",
                        uniform_velocity,
                        "Uniform: the velocity [m/s].");
      prm.leave_subsection();

      prm.enter_subsection("Time");
      prm.add_parameter("end time", end_time, "[s]");
      prm.add_parameter("time step",
                        time_step,
                        "Given step [s]; 0: from the Courant number.");
      prm.add_parameter("Courant number",
                        courant_number,
                        "C of dt = C h_min / (p max |u|) (SSP-RK3 with "
                        "continuous elements: stable up to about 0.3).");
      prm.leave_subsection();

      prm.enter_subsection("Output");
      prm.add_parameter("directory", directory, "Directory of all output.");
      prm.add_parameter("vtu interval",
                        vtu_interval,
                        "VTU frame every this many steps (0: the last only).");
      prm.add_parameter("progress interval",
                        progress_interval,
                        "Seconds between progress lines.");
      prm.add_parameter("timer summary", timer_summary, "Print the timers.");
      prm.leave_subsection();
    }
    prm.leave_subsection();
    prm.enter_subsection("Level set");
    level_set.add_parameters(prm);
    prm.leave_subsection();
  }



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



  template <int dim>
  void
  run_level_set_scene(const LevelSetSceneData     &data,
                      std::ostream                &log,
                      const MPI_Comm               comm,
                      const std::function<void()> &before_output)
  {
    // ------------------------------------------------ checks, before output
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

    std::unique_ptr<Function<dim>> shape;
    if (data.shape == "disk")
      shape = std::make_unique<BallDistance<dim>>(centre, data.radius);
    else
      shape = std::make_unique<SlottedDiskDistance<dim>>(centre,
                                                         data.radius,
                                                         data.slot_width,
                                                         data.slot_depth);
    std::unique_ptr<Function<dim>> velocity;
    if (data.velocity == "single vortex")
      velocity = std::make_unique<SingleVortexVelocity<dim>>(data.period);
    else if (data.velocity == "rotation")
      velocity = std::make_unique<RotationVelocity<dim>>(rotation_centre,
                                                         data.angular_velocity);
    else
      velocity = std::make_unique<UniformVelocity<dim>>(uniform);

    parallel::distributed::Triangulation<dim> mesh(comm);
    GridGenerator::subdivided_hyper_rectangle(mesh, cells, lower, upper);
    mesh.refine_global(data.refinements);
    refine_near_interface(mesh,
                          *shape,
                          data.interface_refinements,
                          data.level_set);
    // the degree is a template argument: 1 and 2 are built
    const auto run = [&](auto &solver) {
      solver.setup();
      solver.set_signed_distance(*shape);
      const LevelSetStatistics s0 = solver.statistics();
      check_input(s0.min < 0.5 && s0.max > 0.5,
                  "parameters '" + S + "Shape'",
                  "the initial level set never crosses 1/2 (phi in [" +
                    to_string(s0.min) + ", " + to_string(s0.max) +
                    "]): the shape lies outside the box or covers it",
                  "a shape whose boundary lies inside the box");
      const double h = solver.cell_size();
      check_input(data.radius > solver.epsilon(),
                  "parameter '" + S + "Shape/radius'",
                  to_string(data.radius) + " m, below the interface width " +
                    to_string(solver.epsilon()) + " m",
                  "a radius of several interface widths (refine the mesh)");

      // -------------------------------------------- output
      const bool root = Utilities::MPI::this_mpi_process(comm) == 0;
      if (before_output)
        before_output();
      if (root)
        create_directories(data.directory);
      log << "Level set scene (" << dim << "D): " << data.shape << " in "
          << data.velocity << ", " << mesh.n_global_active_cells() << " cells, "
          << solver.dof_handler().n_dofs() << " DoFs (Q"
          << data.level_set.degree << "), h_min " << h << " m, interface "
          << "width eps " << solver.epsilon() << " m, "
          << data.level_set.reinitialization_steps
          << " reinitialisation steps per step\n";

      // phase 1: int phi dx; phase 2: the rest of the box
      double box_volume = 1;
      for (int d = 0; d < dim; ++d)
        box_volume *= upper[d] - lower[d];
      if (data.radius < 1.5 * solver.cell_size())
        log << "  note: the shape's radius " << data.radius
            << " m spans fewer than three cells: the profile is about as wide "
               "as the shape (phi stays well below 1 inside) and the shape "
               "error is large; raise 'Level set scene/Geometry/refinements' "
               "or 'interface refinements' to resolve it\n";
      IO::CSVWriter statistics;
      if (root)
        statistics.open(data.directory + "/statistics.csv",
                        {"time",
                         "step",
                         "dt",
                         "volume",
                         "volume_phase_2",
                         "relative_volume_change",
                         "min_phi",
                         "max_phi"});
      const auto add_statistics = [&](const unsigned long step,
                                      const double        dt) {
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
                              dt,
                              s.volume,
                              box_volume - s.volume,
                              (s.volume - s0.volume) / s0.volume,
                              s.min,
                              s.max});
      };
      unsigned int                                frame = 0;
      std::vector<std::pair<double, std::string>> series;
      const auto                                  write_frame = [&]() {
        DataOut<dim> out;
        out.attach_dof_handler(solver.dof_handler());
        out.add_data_vector(solver.solution(), "phi");
        out.build_patches(solver.mapping(), data.level_set.degree);
        const std::string record =
          out.write_vtu_with_pvtu_record(data.directory + "/",
                                         "level_set",
                                         frame++,
                                         comm,
                                         4);
        series.emplace_back(solver.time(), record);
        if (root)
          write_file_atomically(data.directory + "/level_set.pvd",
                                [&](std::ostream &o) {
                                  DataOutBase::write_pvd_record(o, series);
                                });
      };

      add_statistics(0, 0);
      SectionTimer     timer;
      ProgressReporter progress(log, 0, data.end_time, data.progress_interval);
      const auto       start = std::chrono::steady_clock::now();
      unsigned long    step = 0, mesh_changes = 0;
      double           t = 0;
      while (t < data.end_time * (1 - 1e-12))
        {
          double dt = data.time_step;
          if (dt == 0)
            {
              dt = solver.time_step(*velocity, data.courant_number);
              if (!std::isfinite(dt))
                dt = data.end_time / 100;
            }
          // land on the end time without a sliver step
          const double left = data.end_time - t;
          dt                = left / std::ceil(left / dt * (1 - 1e-12));
          {
            SectionTimer::Scope scope(&timer, "advection + reinitialisation");
            solver.advance(dt, *velocity);
          }
          if (data.interface_refinements > 0 &&
              (step + 1) % data.refinement_interval == 0)
            {
              SectionTimer::Scope scope(&timer, "mesh adaptation");
              for (unsigned int pass = 0;
                   pass < data.interface_refinements &&
                   solver.flag_interface_cells(data.refinements,
                                               data.interface_refinements);
                   ++pass)
                {
                  solver.prepare_mesh_change();
                  mesh.execute_coarsening_and_refinement();
                  solver.finish_mesh_change();
                  ++mesh_changes;
                }
            }
          t = solver.time();
          ++step;
          {
            SectionTimer::Scope scope(&timer, "statistics");
            add_statistics(step, dt);
          }
          if (data.vtu_interval > 0 && step % data.vtu_interval == 0)
            {
              SectionTimer::Scope scope(&timer, "output");
              write_frame();
            }
          progress.update(step, t);
        }
      const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
      if (data.vtu_interval == 0 || step % data.vtu_interval != 0)
        {
          SectionTimer::Scope scope(&timer, "output");
          write_frame();
        }
      progress.finish(step, t);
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
                      s0.volume;
      if (root)
        write_file_atomically(data.directory + "/result.csv",
                              [&](std::ostream &o) {
                                o << "cells,dofs,h_min,epsilon,steps,seconds,"
                                     "relative_volume_change,l1_shape_error,"
                                     "relative_l1_shape_error\n"
                                  << mesh.n_global_active_cells() << ','
                                  << solver.dof_handler().n_dofs() << ',' << h
                                  << ',' << solver.epsilon() << ',' << step
                                  << ',' << seconds << ','
                                  << (s.volume - s0.volume) / s0.volume << ','
                                  << error << ',' << error / area << '\n';
                              });
      log << "volume change " << (s.volume - s0.volume) / s0.volume
          << " (relative), L1 shape error against the initial shape " << error
          << " (" << error / area << " of its size), phi in [" << s.min << ", "
          << s.max << "]\n"
          << "wrote " << data.directory
          << "/statistics.csv, result.csv, level_set.pvd (VTU frames)\n";
      if (data.timer_summary)
        timer.print_summary(log, comm);
    };
    if (data.level_set.degree == 1)
      {
        LevelSetSolver<dim, 1> solver(mesh, data.level_set);
        run(solver);
      }
    else
      {
        LevelSetSolver<dim, 2> solver(mesh, data.level_set);
        run(solver);
      }
  }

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
