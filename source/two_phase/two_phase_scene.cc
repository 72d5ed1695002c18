#include <meltdem/core/atomic_file.h>
#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/core/progress_reporter.h>
#include <meltdem/core/section_timer.h>
#include <meltdem/flow/navier_stokes_solver.h>
#include <meltdem/io/csv.h>
#include <meltdem/level_set/level_set_solver.h>
#include <meltdem/level_set/shapes.h>
#include <meltdem/two_phase/two_phase_material.h>
#include <meltdem/two_phase/two_phase_scene.h>

#include <deal.II/base/function.h>
#include <deal.II/base/utilities.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/data_out.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

namespace MeltDEM::TwoPhase
{
  void
  TwoPhaseSceneData::add_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Two phase scene");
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
      prm.add_parameter("no slip boundaries",
                        no_slip,
                        "Box faces with u = 0 (ids 0/1: x min/max, 2/3: y, "
                        "4/5: z), comma separated.");
      prm.add_parameter("free slip boundaries",
                        free_slip,
                        "Box faces with u . n = 0 and no tangential traction; "
                        "faces in neither list are do-nothing outflows.");
      prm.add_parameter("interface refinements",
                        interface_refinements,
                        "Extra refinement levels where the interface profile "
                        "is; the interface width follows the finest cells.",
                        Patterns::Integer(0, 6));
      prm.add_parameter("refinement interval",
                        refinement_interval,
                        "With interface refinements: adapt the mesh every "
                        "this many steps (velocity, pressure and phi carried "
                        "over).",
                        Patterns::Integer(1));
      prm.leave_subsection();

      prm.enter_subsection("Interface");
      prm.add_parameter("shape",
                        shape,
                        "Phase 1 (phi = 1): a bubble or drop (disk, sphere "
                        "in 3D), or a layer below 'layer height' along the "
                        "last coordinate (a pool; gas above).",
                        Patterns::Selection("bubble|layer"));
      prm.add_parameter("centre", centre, "Bubble centre [m].");
      prm.add_parameter("radius", radius, "Bubble radius [m].");
      prm.add_parameter("layer height",
                        layer_height,
                        "Mean height of the layer's surface [m].");
      prm.add_parameter("amplitude",
                        amplitude,
                        "Amplitude of a cosine wave on the layer's surface, "
                        "one wavelength across the box in x [m].");
      prm.leave_subsection();

      prm.enter_subsection("Phases");
      prm.add_parameter("density 1",
                        density_1,
                        "rho of phase 1 (phi = 1) [kg/m^3].");
      prm.add_parameter("viscosity 1", viscosity_1, "mu of phase 1 [Pa s].");
      prm.add_parameter("density 2", density_2, "rho of phase 2 [kg/m^3].");
      prm.add_parameter("viscosity 2", viscosity_2, "mu of phase 2 [Pa s].");
      prm.add_parameter("surface tension",
                        surface_tension,
                        "sigma [N/m] (continuum surface force).");
      prm.add_parameter("gravity", gravity, "g [m/s^2].");
      prm.leave_subsection();

      prm.enter_subsection("Time");
      prm.add_parameter("end time", end_time, "T [s].");
      prm.add_parameter("time step",
                        time_step,
                        "dt [s]; 0: the smaller of the Courant step and the "
                        "capillary limit. A given step above the capillary "
                        "limit is refused.");
      prm.add_parameter("Courant number",
                        courant_number,
                        "C in dt = C h / (k max |u|).");
      prm.leave_subsection();

      prm.enter_subsection("Output");
      prm.add_parameter("directory", directory, "Output directory.");
      prm.add_parameter("vtu interval",
                        vtu_interval,
                        "Write a VTU frame every this many steps (0: at the "
                        "end only).");
      prm.add_parameter("progress interval",
                        progress_interval,
                        "Wall-clock seconds between progress lines.");
      prm.add_parameter("timer summary", timer_summary, "Print the timers.");
      prm.leave_subsection();
    }
    prm.leave_subsection();
  }



  double
  capillary_time_step(const double rho_1,
                      const double rho_2,
                      const double sigma,
                      const double dx)
  {
    return sigma > 0 ? std::sqrt((rho_1 + rho_2) * dx * dx * dx /
                                 (4. * numbers::PI * sigma)) :
                       std::numeric_limits<double>::infinity();
  }



  namespace
  {
    /// d = x_last - (h + a cos(2 pi (x_0 - x_lo) / L)): negative below the
    /// surface (a distance for small slopes; reinitialisation keeps the
    /// profile).
    template <int dim>
    class LayerDistance : public Function<dim>
    {
    public:
      LayerDistance(const double height,
                    const double amplitude,
                    const double x_lo,
                    const double length)
        : height(height)
        , amplitude(amplitude)
        , x_lo(x_lo)
        , length(length)
      {
      }

      double
      value(const Point<dim> &x, const unsigned int = 0) const override
      {
        return x[dim - 1] -
               (height + amplitude *
                           std::cos(2. * numbers::PI * (x[0] - x_lo) / length));
      }

    private:
      const double height, amplitude, x_lo, length;
    };

    /// Box face ids of a comma-separated list.
    template <int dim>
    std::set<types::boundary_id>
    parse_faces(const std::string &text, const std::string &parameter)
    {
      std::set<types::boundary_id> ids;
      for (const auto &item : Utilities::split_string_list(text, ','))
        {
          int id = -1;
          try
            {
              id = Utilities::string_to_int(item);
            }
          catch (...)
            {
            }
          check_input(id >= 0 && id < 2 * dim,
                      "parameter '" + parameter + "'",
                      "'" + item + "'",
                      "box face ids 0 ... " + std::to_string(2 * dim - 1));
          check_input(ids.insert(id).second,
                      "parameter '" + parameter + "'",
                      "face " + item + " named twice",
                      "each face once");
        }
      return ids;
    }
  } // namespace



  template <int dim>
  void
  run_two_phase_scene(const TwoPhaseSceneData     &data,
                      std::ostream                &log,
                      const MPI_Comm               comm,
                      const std::function<void()> &before_output)
  {
    // ------------------------------------------------ checks, before output
    const std::string S = "Two phase scene/";
    // a viscosity varying in space needs the symmetric-gradient form
    Flow::NavierStokesData flow_data = data.flow;
    flow_data.symmetric_gradient     = true;
    flow_data.check("Flow");
    check_input(flow_data.velocity_degree == 2,
                "parameter 'Flow/velocity degree'",
                std::to_string(flow_data.velocity_degree),
                "2 (the two-phase scene is built for Q2/Q1)");
    data.level_set.check("Level set");
    const auto positive = [&](const double v, const std::string &name) {
      check_input(v > 0 && std::isfinite(v),
                  "parameter '" + S + name + "'",
                  to_string(v),
                  "a finite number > 0");
    };
    const Point<dim> lower(
      parse_point<dim>(data.lower, S + "Geometry/lower corner"));
    const Point<dim> upper(
      parse_point<dim>(data.upper, S + "Geometry/upper corner"));
    const std::vector<unsigned int> cells =
      parse_subdivisions<dim>(data.subdivisions, S + "Geometry/subdivisions");
    for (int d = 0; d < dim; ++d)
      check_input(upper[d] > lower[d],
                  "parameter '" + S + "Geometry/upper corner'",
                  "not above the lower corner",
                  "upper > lower in every direction");
    const auto no_slip =
      parse_faces<dim>(data.no_slip, S + "Geometry/no slip boundaries");
    const auto free_slip =
      parse_faces<dim>(data.free_slip, S + "Geometry/free slip boundaries");
    for (const auto id : free_slip)
      check_input(no_slip.count(id) == 0,
                  "parameter '" + S + "Geometry/free slip boundaries'",
                  "face " + std::to_string(id) + " is also a no-slip face",
                  "one condition per face");
    positive(data.density_1, "Phases/density 1");
    positive(data.density_2, "Phases/density 2");
    positive(data.viscosity_1, "Phases/viscosity 1");
    positive(data.viscosity_2, "Phases/viscosity 2");
    check_input(data.surface_tension >= 0 &&
                  std::isfinite(data.surface_tension),
                "parameter '" + S + "Phases/surface tension'",
                to_string(data.surface_tension),
                "a finite sigma >= 0");
    const Tensor<1, dim> gravity(
      parse_point<dim>(data.gravity, S + "Phases/gravity"));
    positive(data.end_time, "Time/end time");
    check_input(data.time_step >= 0 && std::isfinite(data.time_step),
                "parameter '" + S + "Time/time step'",
                to_string(data.time_step),
                "0 (from the Courant and capillary limits) or a step > 0");
    positive(data.courant_number, "Time/Courant number");
    const bool       bubble = data.shape == "bubble";
    const Point<dim> centre =
      parse_point<dim>(data.centre, S + "Interface/centre");
    std::unique_ptr<Function<dim>> shape;
    if (bubble)
      {
        positive(data.radius, "Interface/radius");
        shape =
          std::make_unique<LevelSet::BallDistance<dim>>(centre, data.radius);
      }
    else
      {
        check_input(std::isfinite(data.amplitude) &&
                      std::abs(data.amplitude) <
                        std::min(data.layer_height - lower[dim - 1],
                                 upper[dim - 1] - data.layer_height),
                    "parameter '" + S + "Interface/amplitude'",
                    to_string(data.amplitude),
                    "a wave that stays inside the box");
        shape = std::make_unique<LayerDistance<dim>>(data.layer_height,
                                                     data.amplitude,
                                                     lower[0],
                                                     upper[0] - lower[0]);
      }

    parallel::distributed::Triangulation<dim> mesh(
      comm,
      Triangulation<dim>::limit_level_difference_at_vertices,
      parallel::distributed::Triangulation<dim>::construct_multigrid_hierarchy);
    GridGenerator::subdivided_hyper_rectangle(mesh, cells, lower, upper, true);
    mesh.refine_global(data.refinements);
    LevelSet::refine_near_interface(mesh,
                                    *shape,
                                    data.interface_refinements,
                                    data.level_set);
    const PhaseProperties phase_1{data.density_1, data.viscosity_1};
    const PhaseProperties phase_2{data.density_2, data.viscosity_2};

    // the level-set degree is a template argument: 1 and 2 are built
    const auto run = [&](auto &level_set, auto degree_constant) {
      constexpr int degree = decltype(degree_constant)::value;
      Flow::NavierStokesSolver<dim, 2> flow(mesh, flow_data);
      const auto zero = std::make_shared<Functions::ZeroFunction<dim>>(dim);
      for (const auto id : no_slip)
        flow.set_dirichlet(id, zero);
      for (const auto id : free_slip)
        flow.set_free_slip(id);
      flow.setup();
      level_set.set_velocity_dof_handler(flow.velocity_dof_handler());
      level_set.setup();
      level_set.set_signed_distance(*shape);
      const auto s0 = level_set.phase_statistics();
      {
        const auto range = level_set.statistics();
        check_input(range.min < 0.5 && range.max > 0.5,
                    "parameters '" + S + "Interface'",
                    "the initial level set never crosses 1/2 (phi in [" +
                      to_string(range.min) + ", " + to_string(range.max) +
                      "]): the interface lies outside the box",
                    "an interface inside the box");
      }
      const double eps     = level_set.epsilon();
      const double h       = flow.cell_size();
      const double spacing = level_set.cell_size() / data.level_set.degree;
      if (bubble)
        check_input(data.radius > 2 * eps,
                    "parameter '" + S + "Interface/radius'",
                    to_string(data.radius) +
                      " m, less than two interface widths (eps = " +
                      to_string(eps) + " m)",
                    "a larger bubble or a finer mesh ('Geometry/refinements' "
                    "or 'interface refinements')");
      const double dt_capillary = capillary_time_step(data.density_1,
                                                      data.density_2,
                                                      data.surface_tension,
                                                      spacing);
      check_input(data.time_step <= dt_capillary,
                  "parameter '" + S + "Time/time step'",
                  to_string(data.time_step) +
                    " s, above the capillary limit dt_sigma = sqrt((rho_1 + "
                    "rho_2) dx^3 / (4 pi sigma)) = " +
                    to_string(dt_capillary) + " s (dx = " + to_string(spacing) +
                    " m)",
                  "a step <= " + to_string(dt_capillary) +
                    " s, or 0 (chosen automatically)");

      auto material =
        std::make_shared<TwoPhaseMaterial<dim, degree>>(level_set,
                                                        phase_1,
                                                        phase_2,
                                                        data.surface_tension,
                                                        gravity);
      const auto update_material = [&]() {
        if (data.surface_tension > 0)
          level_set.compute_normal_and_curvature();
        material->update();
        flow.set_material_field(material);
        flow.update_material();
      };
      update_material();

      // -------------------------------------------- output
      const bool root = Utilities::MPI::this_mpi_process(comm) == 0;
      if (before_output)
        before_output();
      if (root)
        create_directories(data.directory);
      log << "Two phase scene (" << dim
          << "D): " << (bubble ? "bubble" : "layer") << ", "
          << mesh.n_global_active_cells() << " cells, "
          << flow.velocity_dof_handler().n_dofs() << " + "
          << flow.pressure_dof_handler().n_dofs() << " flow DoFs, "
          << level_set.dof_handler().n_dofs() << " level-set DoFs (Q"
          << data.level_set.degree << "), h_min " << h << " m, eps " << eps
          << " m\n  phase 1: rho " << data.density_1 << " kg/m^3, mu "
          << data.viscosity_1 << " Pa s; phase 2: rho " << data.density_2
          << ", mu " << data.viscosity_2 << "; sigma " << data.surface_tension
          << " N/m; |g| " << gravity.norm()
          << " m/s^2\n  capillary time-step limit " << dt_capillary
          << " s (dx = " << spacing << " m)\n";
      if (bubble && data.radius < 1.5 * h)
        log << "  note: the bubble's radius " << data.radius
            << " m spans fewer than three cells: its curvature and shape "
               "are not resolved; raise 'Two phase scene/Geometry/"
               "refinements' or 'interface refinements'\n";

      // phase 2: the rest of the box
      double box_volume = 1;
      for (int d = 0; d < dim; ++d)
        box_volume *= upper[d] - lower[d];
      // rise direction: against gravity (else the last axis)
      Tensor<1, dim> up;
      if (gravity.norm() > 0)
        up = -gravity / gravity.norm();
      else
        up[dim - 1] = 1;
      const auto circularity = [&](const LevelSet::PhaseStatistics<dim> &s) {
        // perimeter (surface) of the equal-volume disk (sphere) over the
        // interface measure
        const double equal =
          dim == 2 ?
            2. * std::sqrt(numbers::PI * s.sharp_volume) :
            std::cbrt(numbers::PI) * std::pow(6. * s.sharp_volume, 2. / 3.);
        return equal / s.interface_area;
      };
      std::vector<std::string> columns = {"time",
                                          "step",
                                          "dt",
                                          "volume",
                                          "relative_volume_change",
                                          "sharp_volume",
                                          "volume_phase_2"};
      const char              *axes[3] = {"x", "y", "z"};
      for (int d = 0; d < dim; ++d)
        columns.push_back(std::string("centroid_") + axes[d]);
      for (int d = 0; d < dim; ++d)
        columns.push_back(std::string("velocity_") + axes[d]);
      for (const char *c : {"interface_lowest",
                            "interface_highest",
                            "rise_velocity",
                            dim == 2 ? "circularity" : "sphericity",
                            "kinetic_energy",
                            "divergence_l2",
                            "max_velocity",
                            "iterations"})
        columns.push_back(c);
      IO::CSVWriter statistics;
      if (root)
        statistics.open(data.directory + "/statistics.csv", columns);
      struct Extremes
      {
        double min_circularity = 2, t_min_circularity = 0;
        double max_rise = -1e300, t_max_rise = 0;
      } extremes;
      const auto add_statistics = [&](const unsigned long step,
                                      const double        dt,
                                      const unsigned int  iterations) {
        if (data.surface_tension == 0) // else current from the step
          level_set.compute_normal_and_curvature();
        const auto s = level_set.phase_statistics(&flow.solution().block(0));
        const Flow::FlowStatistics f = flow.statistics();
        if (!std::isfinite(s.volume) || !std::isfinite(f.kinetic_energy))
          throw SimulationError(
            "at t = " + to_string(s.time) +
            " s the two-phase state became infinite or NaN: lower "
            "'Two phase scene/Time/Courant number' or the time step");
        const double rise = s.velocity * up, c = circularity(s);
        if (c < extremes.min_circularity)
          extremes = {c, s.time, extremes.max_rise, extremes.t_max_rise};
        if (rise > extremes.max_rise)
          {
            extremes.max_rise   = rise;
            extremes.t_max_rise = s.time;
          }
        if (!root)
          return;
        std::vector<double> row = {s.time,
                                   double(step),
                                   dt,
                                   s.volume,
                                   (s.volume - s0.volume) / s0.volume,
                                   s.sharp_volume,
                                   box_volume - s.volume};
        for (int d = 0; d < dim; ++d)
          row.push_back(s.centroid[d]);
        for (int d = 0; d < dim; ++d)
          row.push_back(s.velocity[d]);
        for (const double v : {s.interface_lowest,
                               s.interface_highest,
                               rise,
                               c,
                               f.kinetic_energy,
                               f.divergence_l2,
                               f.max_velocity,
                               double(iterations)})
          row.push_back(v);
        statistics.add_row(row);
      };
      unsigned int                                frame = 0;
      std::vector<std::pair<double, std::string>> series;
      const auto                                  write_frame = [&]() {
        DataOut<dim>             out;
        std::vector<std::string> names(dim, "velocity");
        std::vector<DataComponentInterpretation::DataComponentInterpretation>
          kinds(dim, DataComponentInterpretation::component_is_part_of_vector);
        out.attach_dof_handler(flow.velocity_dof_handler());
        out.add_data_vector(flow.solution().block(0),
                            names,
                            DataOut<dim>::type_dof_data,
                            kinds);
        out.add_data_vector(flow.pressure_dof_handler(),
                            flow.solution().block(1),
                            "pressure");
        out.add_data_vector(level_set.dof_handler(),
                            level_set.solution(),
                            "phi");
        out.build_patches(flow.mapping(), 2);
        const std::string record =
          out.write_vtu_with_pvtu_record(data.directory + "/",
                                         "two_phase",
                                         frame++,
                                         comm,
                                         4);
        series.emplace_back(flow.time(), record);
        if (root)
          write_file_atomically(data.directory + "/two_phase.pvd",
                                [&](std::ostream &o) {
                                  DataOutBase::write_pvd_record(o, series);
                                });
      };

      add_statistics(0, 0, 0);
      SectionTimer     timer;
      ProgressReporter progress(log, 0, data.end_time, data.progress_interval);
      const auto       start = std::chrono::steady_clock::now();
      unsigned long    step = 0, mesh_changes = 0;
      double           t = 0, last_dt = 0;
      bool             have_old = false;
      LinearAlgebra::distributed::Vector<double> u_old, u_start, u_end;
      while (t < data.end_time * (1 - 1e-12))
        {
          double dt = data.time_step;
          if (dt == 0)
            {
              dt =
                std::min({flow.courant_time_step(data.courant_number),
                          level_set.time_step(flow.solution().block(0),
                                              data.courant_number),
                          dt_capillary,
                          last_dt > 0 ? 1.2 * last_dt : data.end_time / 100});
            }
          // land on the end time without a sliver step
          const double left = data.end_time - t;
          dt                = left / std::ceil(left / dt * (1 - 1e-12));
          Flow::SolverInfo info;
          {
            SectionTimer::Scope scope(&timer, "level set");
            // the velocity over the step: u^n at t, extrapolated
            // u^n + w (u^n - u^{n-1}) at t + dt
            u_start = flow.solution().block(0);
            u_end   = u_start;
            if (have_old)
              u_end.add(dt / last_dt, u_start, -dt / last_dt, u_old);
            level_set.advance(dt, u_start, u_end);
          }
          {
            SectionTimer::Scope scope(&timer, "material update");
            update_material();
          }
          {
            SectionTimer::Scope scope(&timer, "flow");
            info = flow.advance(dt);
          }
          u_old    = u_start;
          have_old = true;
          last_dt  = dt;
          if (data.interface_refinements > 0 &&
              (step + 1) % data.refinement_interval == 0)
            {
              SectionTimer::Scope scope(&timer, "mesh adaptation");
              for (unsigned int pass = 0;
                   pass < data.interface_refinements &&
                   level_set.flag_interface_cells(data.refinements,
                                                  data.interface_refinements);
                   ++pass)
                {
                  flow.prepare_mesh_change();
                  level_set.prepare_mesh_change();
                  mesh.execute_coarsening_and_refinement();
                  // the level set's finish_mesh_change() needs the flow's
                  // new velocity DoFs, the flow's material the new level
                  // set (update_material())
                  flow.finish_mesh_change();
                  level_set.finish_mesh_change();
                  update_material();
                  have_old = false; // u_old lives on the old mesh
                  ++mesh_changes;
                }
            }
          t = flow.time();
          ++step;
          {
            SectionTimer::Scope scope(&timer, "statistics");
            add_statistics(step, dt, info.iterations);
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
      level_set.compute_normal_and_curvature();
      const auto s = level_set.phase_statistics(&flow.solution().block(0));
      if (root)
        write_file_atomically(
          data.directory + "/result.csv",
          [&](std::ostream &o) {
            o << "cells,h_min,epsilon,steps,seconds,relative_volume_change,"
                 "min_circularity,time_min_circularity,max_rise_velocity,"
                 "time_max_rise_velocity,final_height\n"
              << mesh.n_global_active_cells() << ',' << h << ',' << eps << ','
              << step << ',' << seconds << ','
              << (s.volume - s0.volume) / s0.volume << ','
              << extremes.min_circularity << ',' << extremes.t_min_circularity
              << ',' << extremes.max_rise << ',' << extremes.t_max_rise << ','
              << s.centroid * up << '\n';
          });
      log << "volume change " << (s.volume - s0.volume) / s0.volume
          << " (relative); " << (dim == 2 ? "circularity" : "sphericity")
          << " min " << extremes.min_circularity
          << " at t = " << extremes.t_min_circularity
          << " s; rise velocity max " << extremes.max_rise
          << " m/s at t = " << extremes.t_max_rise << " s; centroid height "
          << s.centroid * up << " m at t = " << t << " s\nwrote "
          << data.directory
          << "/statistics.csv, result.csv, two_phase.pvd (VTU frames)\n";
      if (data.timer_summary)
        timer.print_summary(log, comm);
    };
    if (data.level_set.degree == 1)
      {
        LevelSet::LevelSetSolver<dim, 1> level_set(mesh, data.level_set);
        run(level_set, std::integral_constant<int, 1>());
      }
    else
      {
        LevelSet::LevelSetSolver<dim, 2> level_set(mesh, data.level_set);
        run(level_set, std::integral_constant<int, 2>());
      }
  }

  template void
  run_two_phase_scene<2>(const TwoPhaseSceneData &,
                         std::ostream &,
                         const MPI_Comm,
                         const std::function<void()> &);
  template void
  run_two_phase_scene<3>(const TwoPhaseSceneData &,
                         std::ostream &,
                         const MPI_Comm,
                         const std::function<void()> &);
} // namespace MeltDEM::TwoPhase
