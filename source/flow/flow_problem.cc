#include <meltdem/core/atomic_file.h>
#include <meltdem/core/exceptions.h>
#include <meltdem/core/mesh_flags.h>
#include <meltdem/core/mesh_limits.h>
#include <meltdem/flow/flow_field_output.h>
#include <meltdem/flow/flow_problem.h>
#include <meltdem/level_set/capillary_force.h>
#include <meltdem/level_set/shapes.h>

#include <deal.II/numerics/data_out.h>

#include <filesystem>
#include <sstream>

namespace MeltDEM::Flow
{
  namespace
  {
    /// rho g plus the capillary force, one point lookup per point.
    template <int dim>
    class Forces : public Function<dim>
    {
    public:
      Forces(const std::vector<double>            &g,
             const std::shared_ptr<Function<dim>> &capillary)
        : Function<dim>(dim)
        , g(g)
        , capillary(capillary)
      {
      }
      void
      vector_value(const Point<dim> &x, Vector<double> &f) const override
      {
        if (capillary)
          capillary->vector_value(x, f);
        else
          f = 0;
        for (int d = 0; d < dim; ++d)
          f[d] += g[d];
      }
      double
      value(const Point<dim> &x, const unsigned int c) const override
      {
        Vector<double> f(dim);
        vector_value(x, f);
        return f[c];
      }

    private:
      const std::vector<double>            g;
      const std::shared_ptr<Function<dim>> capillary;
    };

    /// Stop with a message once the state is no longer finite.
    void
    check_finite(const FlowStatistics &s, const double t)
    {
      if (!std::isfinite(s.kinetic_energy) || !std::isfinite(s.max_velocity))
        throw SimulationError(
          "at t = " + to_string(t) +
          " s the flow state became infinite or NaN. Reduce 'Flow "
          "scene/Time/time step' (or the Courant number), or raise 'Flow/"
          "penalty' if a stiff obstacle penalty stalls the linear solver.");
    }

    /// @p row followed by the dim components of the mean velocity of @p s.
    template <int dim>
    std::vector<double>
    with_mean_velocity(std::vector<double> row, const FlowStatistics &s)
    {
      for (int d = 0; d < dim; ++d)
        row.push_back(s.mean_velocity[d]);
      return row;
    }

    /// Obstacle centres as text "x y (z) x y (z) ...", exact.
    template <int dim>
    std::string
    centres_text(const std::vector<RigidBodyState<dim>> &obstacles)
    {
      std::ostringstream out;
      out.precision(17);
      for (const auto &o : obstacles)
        for (int d = 0; d < dim; ++d)
          out << o.centre[d] << " ";
      return out.str();
    }
  } // namespace



  template <int dim, int degree>
  FlowProblem<dim, degree>::FlowProblem(const FlowSceneData &scene_data,
                                        std::ostream        &log,
                                        const MPI_Comm       comm)
    : data(scene_data)
    , log(log)
    , comm(comm)
    , root(Utilities::MPI::this_mpi_process(comm) == 0)
    , geometry((data.flow.check("Flow"), data))
    , mesh(comm,
           Triangulation<dim>::limit_level_difference_at_vertices,
           parallel::distributed::Triangulation<
             dim>::construct_multigrid_hierarchy)
    , obstacles(geometry.obstacles)
    , solver(mesh, data.flow)
    , checkpoints(data.checkpoint.location(data.directory))
    , frames(data.directory, "flow", comm)
    , exchange(comm)
  {
    data.checkpoint.check("Checkpoint");
    check_input(!data.checkpoint.restart || !is_steady(),
                "parameter 'Checkpoint/restart'",
                "true for a steady flow scene (mode " + data.mode + ")",
                "restart = false (a steady solve has no time to continue)");
    check_input(data.drop_radius == 0 || !data.move_obstacles ||
                  data.refinement_interval == 0 ||
                  data.obstacle_refinements == 0,
                "parameter 'Flow scene/Obstacles/refinement interval'",
                "a mesh that follows moving obstacles together with a static "
                "drop (the drop's level set is not carried over mesh changes)",
                "refinement interval = 0, or no drop");
    geometry.create_coarse_mesh(mesh);
    std::unique_ptr<CheckpointReader> reader;
    if (data.checkpoint.restart)
      {
        reader =
          std::make_unique<CheckpointReader>(checkpoints, kind(), dim, comm);
        check_input(reader->get_unsigned("degree") == degree,
                    "checkpoint '" + reader->path() + "'",
                    "written with velocity degree " + reader->get("degree"),
                    "'Flow/velocity degree' of the interrupted run");
        load_mesh(*reader, mesh);
      }
    else
      {
        check_mesh_memory(mesh.n_global_active_cells() *
                            std::pow(2., dim * data.refinements),
                          dim,
                          "parameter 'Flow scene/Geometry/refinements'",
                          comm);
        mesh.refine_global(data.refinements);
        // refinement around the obstacles: flags move every cell one level
        // towards its target
        for (unsigned int level = 0; level < data.obstacle_refinements; ++level)
          if (geometry.flag_for_obstacles(mesh,
                                          obstacles,
                                          data.obstacle_refinements) &&
              flags_change_mesh(mesh,
                                "parameter 'Flow scene/Obstacles/refinements'"))
            {
              mesh.execute_coarsening_and_refinement();
              while (geometry.flag_periodic_mismatch(mesh))
                mesh.execute_coarsening_and_refinement();
            }
      }

    // a static drop: its level set on the same mesh (not advected), the
    // capillary force
    std::shared_ptr<Function<dim>> capillary;
    if (data.drop_radius > 0)
      {
        LevelSet::LevelSetData interface;
        interface.interface_width = data.interface_width;
        interface.check("Flow scene/Interface");
        drop =
          std::make_unique<LevelSet::LevelSetSolver<dim, 2>>(mesh, interface);
        drop->setup();
        drop->set_signed_distance(
          LevelSet::BallDistance<dim>(geometry.drop_centre, data.drop_radius));
        check_input(drop->epsilon() < 0.5 * data.drop_radius,
                    "parameter 'Flow scene/Interface/drop radius'",
                    to_string(data.drop_radius) +
                      " m, less than two interface widths (eps = " +
                      to_string(drop->epsilon()) + " m)",
                    "a drop resolved by the mesh (refine)");
        drop->compute_normal_and_curvature();
        capillary = std::make_shared<LevelSet::CapillaryForce<dim, 2>>(
          *drop,
          data.surface_tension);
      }
    configure_solver(capillary);

    if (reader)
      {
        FlowTimeHistory history;
        history.time     = reader->get_double("time");
        history.last_dt  = reader->get_double("last_dt");
        history.have_old = reader->get_unsigned("have_old") == 1;
        solver.setup_from_serialization(history);
        step         = reader->get_unsigned("step");
        mesh_changes = reader->get_unsigned("mesh_changes");
        last_dt      = history.last_dt;
        std::istringstream centres(reader->get("obstacle_centres"));
        for (auto &o : obstacles)
          for (int d = 0; d < dim; ++d)
            check_input(static_cast<bool>(centres >> o.centre[d]),
                        "checkpoint '" + reader->path() + "'",
                        "it holds fewer obstacles than the scene",
                        "the obstacles of the interrupted run");
        double extra;
        check_input(!(centres >> extra),
                    "checkpoint '" + reader->path() + "'",
                    "it holds more obstacles than the scene",
                    "the obstacles of the interrupted run");
        restarted = true;
      }
    else
      solver.setup();
    exchange.set_flow_regions(cell_region_boxes(mesh));
    set_obstacles();
  }



  template <int dim, int degree>
  void
  FlowProblem<dim, degree>::set_obstacles()
  {
    // each rank owns every n-th obstacle and sends it to the ranks whose
    // cells it reaches
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm),
                       n_ranks = Utilities::MPI::n_mpi_processes(comm);
    std::vector<RigidBodyState<dim>> owned;
    for (unsigned int i = rank; i < obstacles.size(); i += n_ranks)
      owned.push_back(obstacles[i]);
    // and their images across periodic faces
    const auto images = geometry.periodic_images(owned, 0, image_origin);
    owned.insert(owned.end(), images.begin(), images.end());
    solver.set_obstacles(exchange.distribute(owned));
  }



  template <int dim, int degree>
  std::vector<RigidBodyLoad<dim>>
  FlowProblem<dim, degree>::obstacle_loads_on_root()
  {
    auto summed = exchange.sum_partial_loads(solver.obstacle_partial_loads());
    fold_images(summed, image_origin);
    std::vector<RigidBodyLoad<dim>> owned;
    for (const auto &part : summed)
      owned.push_back(part.complete());
    const auto all = Utilities::MPI::gather(comm, owned, 0);
    std::vector<RigidBodyLoad<dim>> loads(obstacles.size());
    if (root)
      {
        const unsigned int n_ranks = all.size();
        for (unsigned int r = 0; r < n_ranks; ++r)
          for (unsigned int k = 0; k < all[r].size(); ++k)
            loads[r + k * n_ranks] = all[r][k];
      }
    return loads;
  }



  template <int dim, int degree>
  void
  FlowProblem<dim, degree>::configure_solver(
    const std::shared_ptr<Function<dim>> &capillary)
  {
    const auto inflow = geometry.inflow();
    for (const auto id : geometry.inflow_ids)
      solver.set_dirichlet(id, inflow);
    for (const auto id : geometry.walls)
      solver.set_dirichlet(id,
                           std::make_shared<Functions::ZeroFunction<dim>>(dim));
    for (const auto id : geometry.free_slip)
      solver.set_free_slip(id);
    for (const auto d : geometry.periodic_directions)
      solver.set_periodic(2 * d, 2 * d + 1, d);
    if (geometry.gravity.norm() > 0 || capillary)
      {
        std::vector<double> g(dim);
        for (int d = 0; d < dim; ++d)
          g[d] = data.flow.density * geometry.gravity[d];
        solver.set_body_force(std::make_shared<Forces<dim>>(g, capillary));
      }
  }



  template <int dim, int degree>
  TimeControl
  FlowProblem<dim, degree>::time_control() const
  {
    return TimeControl(0, data.end_time, EndTimeRule::shorten_last);
  }



  template <int dim, int degree>
  void
  FlowProblem<dim, degree>::start()
  {
    if (root)
      create_directories(data.directory);
    if (data.checkpoint.interval > 0)
      prepare_output_directory(checkpoints,
                               data.checkpoint.directory.empty() ?
                                 "Flow scene/Output/directory" :
                                 "Checkpoint/directory",
                               comm);
    log << "Flow scene: " << data.geometry << " (" << dim << "D), "
        << mesh.n_global_active_cells() << " cells, "
        << solver.velocity_dof_handler().n_dofs() << " + "
        << solver.pressure_dof_handler().n_dofs()
        << " velocity + pressure DoFs (Q" << degree << "/Q" << degree - 1
        << "), smallest cell " << solver.cell_size() << " m, "
        << obstacles.size() << " obstacles, mode " << data.mode << "\n"
        << "  rho " << data.flow.density << " kg/m^3, mu "
        << data.flow.viscosity << " Pa s, penalty eta "
        << penalty_description(data.flow.penalty) << "\n";
    if (drop)
      log << "  static drop: radius " << data.drop_radius << " m, surface "
          << "tension " << data.surface_tension << " N/m, interface width "
          << drop->epsilon() << " m; Young-Laplace pressure jump "
          << data.surface_tension * (dim - 1) / data.drop_radius << " Pa\n";
    for (unsigned int i = 0; i < obstacles.size(); ++i)
      if (obstacles[i].radius < 2 * data.flow.mask_width * solver.cell_size())
        log << "  note: obstacle " << i << " (radius " << obstacles[i].radius
            << " m) is less than two mask widths ("
            << 2 * data.flow.mask_width * solver.cell_size()
            << " m): its smoothed indicator stays below 1 over much of it, "
               "so it acts smaller and more permeable; raise 'Flow scene/"
               "Obstacles/refinements' to resolve it\n";
    if (restarted)
      log << "  restarted from " << checkpoints << " at t = " << solver.time()
          << " s, step " << step << "\n";

    force_columns               = {"time"};
    const auto add_body_columns = [&](const std::string &name, bool torque) {
      const char *axes[] = {"x", "y", "z"};
      for (int d = 0; d < dim; ++d)
        force_columns.push_back(name + "_F" + axes[d]);
      if (torque)
        for (int d = 0; d < axial_dim<dim>; ++d)
          force_columns.push_back(name + "_T" + axes[dim == 2 ? 2 : d]);
      if (data.reference_length > 0 && data.reference_velocity > 0)
        {
          force_columns.push_back(name + "_c_D");
          force_columns.push_back(name + "_c_L");
        }
    };
    if (geometry.cylinder_id != numbers::invalid_boundary_id)
      add_body_columns("cylinder", false);
    for (unsigned int i = 0; i < obstacles.size(); ++i)
      add_body_columns("obstacle" + std::to_string(i), true);
    if (!geometry.pressure_points.empty())
      force_columns.push_back("pressure_difference");
    std::vector<std::string> statistics_columns = {"time",
                                                   "step",
                                                   "time_step",
                                                   "courant_number",
                                                   "kinetic_energy",
                                                   "divergence_l2",
                                                   "linear_iterations"};
    // the superficial velocity: flow rate per area of a periodic box
    for (int d = 0; d < dim; ++d)
      statistics_columns.push_back(std::string("mean_u") + "xyz"[d]);
    if (root)
      {
        if (restarted)
          {
            forces.resume(data.directory + "/forces.csv",
                          force_columns,
                          solver.time());
            statistics.resume(data.directory + "/statistics.csv",
                              statistics_columns,
                              solver.time());
          }
        else
          {
            forces.open(data.directory + "/forces.csv", force_columns);
            statistics.open(data.directory + "/statistics.csv",
                            statistics_columns);
          }
      }
    if (restarted)
      frames.resume(solver.time());
    checkpoint_clock =
      OutputClock(data.checkpoint.interval, data.checkpoint.interval);
    if (restarted)
      checkpoint_clock.due(solver.time(), last_dt);

    if (!is_steady() && data.time_step > 0)
      {
        const double U0 = geometry.characteristic_speed();
        if (U0 > 0)
          {
            const double C = data.time_step * 2 * U0 / solver.cell_size();
            log << "  time step " << data.time_step << " s: Courant number "
                << C << " at the boundary speed " << U0 << " m/s";
            if (C > 1)
              log << " (above 1: the semi-implicit scheme stays stable, but "
                     "expect more iterations and a first-order-like "
                     "accuracy; lower 'Flow scene/Time/time step' for "
                     "accuracy)";
            log << "\n";
          }
      }
  }



  template <int dim, int degree>
  double
  FlowProblem<dim, degree>::proposed_time_step() const
  {
    double dt = data.time_step;
    if (dt == 0)
      {
        dt = solver.courant_time_step(data.courant_number);
        if (!std::isfinite(dt))
          {
            const double U0 = geometry.characteristic_speed();
            dt = U0 > 0 ? data.courant_number * solver.cell_size() / (2 * U0) :
                          data.end_time / 100;
          }
      }
    return dt;
  }



  template <int dim, int degree>
  void
  FlowProblem<dim, degree>::follow_obstacles()
  {
    if (!data.move_obstacles || obstacles.empty() || step == 0)
      return;
    {
      SectionTimer::Scope scope(&timer, "obstacles");
      for (unsigned int i = 0; i < obstacles.size(); ++i)
        {
          obstacles[i].centre += last_dt * obstacles[i].velocity;
          for (int d = 0; d < dim; ++d)
            if (!(obstacles[i].centre[d] > geometry.lower[d] &&
                  obstacles[i].centre[d] < geometry.upper[d]))
              throw SimulationError(
                "at t = " + to_string(solver.time()) + " s obstacle " +
                std::to_string(i) +
                " left the domain (prescribed motion); shorten "
                "'Flow scene/Time/end time' or change its velocity.");
        }
      set_obstacles();
    }
    if (data.refinement_interval > 0 && data.obstacle_refinements > 0 &&
        step % data.refinement_interval == 0)
      {
        SectionTimer::Scope scope(&timer, "mesh adaptation");
        const unsigned long changes_before = mesh_changes;
        // a cell moves one level per pass: as many passes as levels
        const std::string where =
          "parameter 'Flow scene/Obstacles/refinements' "
          "(adapting the mesh to the moving obstacles)";
        for (unsigned int pass = 0;
             pass < data.obstacle_refinements &&
             geometry.flag_for_obstacles(mesh,
                                         obstacles,
                                         data.obstacle_refinements) &&
             flags_change_mesh(mesh, where);
             ++pass)
          {
            do
              {
                solver.prepare_mesh_change();
                mesh.execute_coarsening_and_refinement();
                solver.finish_mesh_change();
              }
            while (geometry.flag_periodic_mismatch(mesh));
            ++mesh_changes;
          }
        if (mesh_changes > changes_before)
          {
            // cells stored as a restart would store them (bit for bit
            // continuation)
            const FlowTimeHistory history = solver.time_history();
            solver.prepare_serialization();
            rebuild_mesh_storage<dim>(
              mesh,
              [&](auto &m) { geometry.create_coarse_mesh(m); },
              data.directory);
            solver.setup_from_serialization(history);
            exchange.set_flow_regions(cell_region_boxes(mesh));
            set_obstacles();
          }
      }
  }



  template <int dim, int degree>
  void
  FlowProblem<dim, degree>::advance(const double dt)
  {
    follow_obstacles();
    {
      SectionTimer::Scope scope(&timer, "time step");
      last_info = solver.advance(dt);
    }
    ++step;
    last_dt         = dt;
    last_statistics = solver.statistics();
    check_finite(last_statistics, solver.time());
  }



  template <int dim, int degree>
  void
  FlowProblem<dim, degree>::write_forces(const double time)
  {
    SectionTimer::Scope scope(&timer, "loads");
    const double        coefficient_scale =
      data.reference_length > 0 && data.reference_velocity > 0 ?
               2. / (data.flow.density * data.reference_velocity *
              data.reference_velocity * data.reference_length) :
               0.;
    std::vector<double> row = {time};
    const auto          add = [&](const Tensor<1, dim> &F) {
      for (int d = 0; d < dim; ++d)
        row.push_back(F[d]);
    };
    const auto add_coefficients = [&](const Tensor<1, dim> &F) {
      if (coefficient_scale > 0)
        {
          row.push_back(coefficient_scale * F[0]);
          row.push_back(coefficient_scale * F[1]);
        }
    };
    if (geometry.cylinder_id != numbers::invalid_boundary_id)
      {
        const Tensor<1, dim> F = solver.boundary_force(geometry.cylinder_id);
        add(F);
        add_coefficients(F);
      }
    for (const auto &load : obstacle_loads_on_root())
      {
        add(load.force);
        for (int d = 0; d < axial_dim<dim>; ++d)
          row.push_back(load.torque[d]);
        add_coefficients(load.force);
      }
    if (!geometry.pressure_points.empty())
      row.push_back(solver.pressure_at(geometry.pressure_points[0]) -
                    solver.pressure_at(geometry.pressure_points[1]));
    if (root)
      forces.add_row(row);
  }



  template <int dim, int degree>
  void
  FlowProblem<dim, degree>::write_frame(const double time)
  {
    SectionTimer::Scope scope(&timer, "output");
    // obstacle mask at the cell centres
    Vector<float>             mask(mesh.n_active_cells());
    std::vector<unsigned int> near;
    const ObstacleSet<dim>   &set = solver.obstacle_set();
    for (const auto &cell : mesh.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const Point<dim> c = cell->center();
          set.candidates(BoundingBox<dim>({c, c}), near);
          Tensor<1, dim> us;
          mask[cell->active_cell_index()] =
            near.empty() ? 0. : std::min(1., set.mask(c, near, us));
        }
    DataOut<dim> out;
    add_flow_fields(out, solver);
    out.add_data_vector(mask, "obstacle_mask", DataOut<dim>::type_cell_data);
    out.build_patches(solver.mapping(), 2);
    frames.write(out, time);
  }



  template <int dim, int degree>
  void
  FlowProblem<dim, degree>::postprocess(const bool final)
  {
    const double t = solver.time();
    if (root)
      statistics.add_row(with_mean_velocity<dim>(
        {t,
         double(step),
         last_dt,
         last_dt * 2 * last_statistics.max_velocity / solver.cell_size(),
         last_statistics.kinetic_energy,
         last_statistics.divergence_l2,
         double(last_info.iterations)},
        last_statistics));
    write_forces(t);
    const bool on_interval =
      data.vtu_interval > 0 && step % data.vtu_interval == 0;
    if (on_interval || final)
      write_frame(t);
  }



  template <int dim, int degree>
  bool
  FlowProblem<dim, degree>::checkpoint_due(const bool final)
  {
    return data.checkpoint.interval > 0 &&
           (checkpoint_clock.due(solver.time(), last_dt) || final);
  }



  template <int dim, int degree>
  void
  FlowProblem<dim, degree>::save()
  {
    SectionTimer::Scope   scope(&timer, "checkpoint");
    CheckpointWriter      writer(checkpoints, step, kind(), dim, comm);
    const FlowTimeHistory history = solver.time_history();
    writer.set("time", history.time);
    writer.set("last_dt", history.last_dt);
    writer.set("have_old", static_cast<unsigned long>(history.have_old));
    writer.set("step", step);
    writer.set("degree", static_cast<unsigned long>(degree));
    writer.set("mesh_changes", mesh_changes);
    writer.set("obstacle_centres", centres_text(obstacles));
    solver.prepare_serialization();
    save_mesh(writer, mesh);
    writer.commit(data.checkpoint.keep);
  }



  template <int dim, int degree>
  void
  FlowProblem<dim, degree>::solve_steady()
  {
    {
      SectionTimer::Scope scope(&timer, "solve");
      last_info =
        data.mode == "steady stokes" ?
          solver.solve() :
          solver.solve_navier_stokes(data.newton_steps, data.steady_tolerance);
    }
    last_statistics = solver.statistics();
    check_finite(last_statistics, 0);
    if (root)
      statistics.add_row(
        with_mean_velocity<dim>({0,
                                 0,
                                 0,
                                 0,
                                 last_statistics.kinetic_energy,
                                 last_statistics.divergence_l2,
                                 double(last_info.iterations)},
                                last_statistics));
    write_forces(0);
    write_frame(0);
    log << "steady state: " << last_info.nonlinear_steps << " Newton steps, "
        << last_info.iterations << " FGMRES iterations, kinetic energy "
        << last_statistics.kinetic_energy << ", ||div u|| "
        << last_statistics.divergence_l2 << "\n";
  }



  template <int dim, int degree>
  void
  FlowProblem<dim, degree>::finish()
  {
    if (mesh_changes > 0)
      log << mesh_changes << " mesh changes following the obstacles, "
          << mesh.n_global_active_cells() << " cells at the end\n";
    log << "wrote " << data.directory
        << "/statistics.csv, forces.csv, flow.pvd (VTU frames)\n";
    if (data.timer_summary)
      timer.print_summary(log, comm);
  }



  template <int dim>
  void
  run_flow_scene(const FlowSceneData         &data,
                 std::ostream                &log,
                 const MPI_Comm               comm,
                 const std::function<void()> &before_output)
  {
    const auto run = [&](auto degree_constant) {
      constexpr int            degree = decltype(degree_constant)::value;
      FlowProblem<dim, degree> problem(data, log, comm);
      check_time_stepping(problem);
      if (before_output)
        before_output();
      if (problem.is_steady())
        {
          problem.start();
          problem.solve_steady();
          problem.finish();
        }
      else
        run_time_loop(problem, log, data.progress_interval);
    };
    if (data.flow.velocity_degree == 3)
      run(std::integral_constant<int, 3>());
    else
      run(std::integral_constant<int, 2>());
  }



  template class FlowProblem<2, 2>;
  template class FlowProblem<2, 3>;
  template class FlowProblem<3, 2>;
  template class FlowProblem<3, 3>;
  template void
  run_flow_scene<2>(const FlowSceneData &,
                    std::ostream &,
                    const MPI_Comm,
                    const std::function<void()> &);
  template void
  run_flow_scene<3>(const FlowSceneData &,
                    std::ostream &,
                    const MPI_Comm,
                    const std::function<void()> &);
} // namespace MeltDEM::Flow
