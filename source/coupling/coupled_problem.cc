#include <meltdem/core/exceptions.h>
#include <meltdem/core/mesh_limits.h>
#include <meltdem/coupling/coupled_problem.h>
#include <meltdem/two_phase/two_phase_scene_data.h>

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

namespace MeltDEM::Coupling
{
  namespace
  {
    /// The flow scene of a coupled scene: a box on the DEM's Domain, walls
    /// except in the DEM's periodic directions, the DEM's gravity.
    Flow::FlowSceneData
    flow_scene_of(const CoupledSceneData &data)
    {
      Flow::FlowSceneData f;
      f.geometry     = "box";
      f.lower        = data.dem.domain_lower;
      f.upper        = data.dem.domain_upper;
      f.subdivisions = data.subdivisions;
      f.refinements  = data.refinements;
      f.inflow       = data.shear_rate != 0 ? "shear" : "none";
      f.shear_rate   = data.shear_rate;
      f.periodic     = data.dem.periodic_directions;
      f.gravity      = data.dem.gravity;
      f.flow         = data.flow;
      f.directory    = data.dem.output.directory;
      return f;
    }

    /// The flow's parameters: with a liquid, a viscosity varying in space
    /// needs the symmetric-gradient form.
    Flow::NavierStokesData
    coupled_flow_data(const CoupledSceneData &data)
    {
      Flow::NavierStokesData f = data.flow;
      if (data.liquid.enabled)
        f.symmetric_gradient = true;
      return f;
    }

    /// The DEM scene inside the coupling: its checkpoints are the
    /// coupling's, which reads them itself.
    DEM::DEMSceneData
    inner_dem_scene(const CoupledSceneData &data)
    {
      DEM::DEMSceneData d  = data.dem;
      d.checkpoint.restart = false;
      return d;
    }

  } // namespace



  template <int dim>
  CoupledProblem<dim>::CoupledProblem(const CoupledSceneData &data,
                                      std::ostream           &log,
                                      const MPI_Comm          comm)
    : data(data)
    , log(log)
    , comm(comm)
    , root(Utilities::MPI::this_mpi_process(comm) == 0)
    , dem(inner_dem_scene(data), log, comm)
    , flow_scene(flow_scene_of(data))
    , mesh(comm,
           Triangulation<dim>::limit_level_difference_at_vertices,
           parallel::distributed::Triangulation<
             dim>::construct_multigrid_hierarchy)
    , flow(mesh, coupled_flow_data(data))
    , exchange(comm)
    , frames(data.dem.output.directory, "flow", comm)
    , checkpoints(data.dem.checkpoint.location(data.dem.output.directory))
  {
    check_input(data.flow_time_step > 0 && std::isfinite(data.flow_time_step),
                "parameter 'Coupled scene/flow time step'",
                to_string(data.flow_time_step),
                "a finite time step > 0");
    check_input(data.flow.velocity_degree == 2,
                "parameter 'Flow/velocity degree'",
                std::to_string(data.flow.velocity_degree),
                "2 (coupled scenes use Taylor-Hood Q2/Q1)");
    geometry = std::make_unique<Flow::FlowGeometry<dim>>(flow_scene);
    geometry->create_coarse_mesh(mesh);
    const double n_cells =
      mesh.n_global_active_cells() * std::pow(2., dim * data.refinements);
    std::unique_ptr<CheckpointReader> reader;
    if (data.dem.checkpoint.restart)
      {
        reader =
          std::make_unique<CheckpointReader>(checkpoints, "coupled", dim, comm);
        check_input(reader->get_unsigned("degree") == 2,
                    "checkpoint '" + reader->path() + "'",
                    "written with velocity degree " + reader->get("degree"),
                    "2, the degree of coupled scenes");
        check_input(reader->get_unsigned("liquid") ==
                      (data.liquid.enabled ? 1u : 0u),
                    "checkpoint '" + reader->path() + "'",
                    std::string("written ") +
                      (data.liquid.enabled ? "without" : "with") + " a liquid",
                    "'Coupled scene/Two phase/enabled' of the interrupted "
                    "run");
        check_input(reader->get_double("flow_cells") == n_cells,
                    "checkpoint '" + reader->path() + "'",
                    "its flow mesh has " + reader->get("flow_cells") +
                      " cells, this scene's " + to_string(n_cells),
                    "'Coupled scene/subdivisions' and 'refinements' of the "
                    "interrupted run");
        load_mesh(*reader, mesh);
      }
    else
      {
        check_mesh_memory(n_cells,
                          dim,
                          "parameter 'Coupled scene/refinements'",
                          comm);
        mesh.refine_global(data.refinements);
      }
    if (data.walls_in_flow && !data.dem.walls.empty())
      {
        wall_solids =
          std::make_unique<WallSolids<dim>>(data.dem.walls,
                                            data.dem.materials.size(),
                                            0.);
        flow.set_solids(wall_solids->solids());
      }
    // a face inside a wall moves with it
    const auto face = [&](const std::shared_ptr<Function<dim>> &f) {
      return wall_solids ?
               WallSolids<dim>::face_velocity(flow.obstacle_set(), f) :
               f;
    };
    for (const auto id : geometry->walls)
      flow.set_dirichlet(id,
                         face(std::make_shared<Functions::ZeroFunction<dim>>(
                           dim)));
    for (const auto id : geometry->inflow_ids)
      flow.set_dirichlet(id, face(geometry->inflow()));
    for (const auto d : geometry->periodic_directions)
      flow.set_periodic(2 * d, 2 * d + 1, d);
    if (data.gap_relief > 0)
      set_up_gap_relief();
    if (data.liquid.enabled)
      {
        // gravity acts through the phases' density (rho g)
        check_liquid_scene(data,
                           geometry->lower[dim - 1],
                           geometry->upper[dim - 1]);
        phases = make_fluid_phases<dim>(mesh,
                                        data.liquid,
                                        data.flow,
                                        data.level_set,
                                        geometry->gravity,
                                        geometry->periodic_directions);
        // the capillary limit of the flow step for the level set's node
        // spacing on this mesh (the loaded one on a restart)
        const double spacing = GridTools::minimal_cell_diameter(mesh) /
                               std::sqrt(double(dim)) / data.level_set.degree;
        const double limit =
          TwoPhase::capillary_time_step(data.liquid.density,
                                        data.flow.density,
                                        data.liquid.surface_tension,
                                        spacing);
        check_input(data.flow_time_step <= limit,
                    "parameter 'Coupled scene/flow time step'",
                    to_string(data.flow_time_step),
                    "at most the capillary limit sqrt((rho_1 + rho_2) dx^3 / "
                    "(4 pi sigma)) = " +
                      to_string(limit) +
                      " s of this mesh (dx = " + to_string(spacing) + " m)");
      }
    else if (geometry->gravity.norm() > 0)
      {
        std::vector<double> g(dim);
        for (int d = 0; d < dim; ++d)
          g[d] = data.flow.density * geometry->gravity[d];
        flow.set_body_force(
          std::make_shared<Functions::ConstantFunction<dim>>(g));
      }
    virtual_mass =
      data.virtual_mass >= 0 ?
        data.virtual_mass :
        4 * (dim == 3 ? 0.5 : 1.) + (data.inner_fluid_inertia ? 0 : 1);
    check_input(std::isfinite(virtual_mass),
                "parameter 'Coupled scene/virtual mass coefficient'",
                to_string(data.virtual_mass),
                "a finite number (negative: automatic)");
    check_input(std::isfinite(data.lubrication_range),
                "parameter 'Coupled scene/lubrication range'",
                to_string(data.lubrication_range),
                "a finite number of cells (negative: automatic)");
    // the lubrication runs before the held loads, which count it with the
    // contact forces
    // negative: automatic, 1 cell for spheres and none for disks
    // (with two phases the model would take the gas's viscosity in the
    // liquid too: none, check_liquid_scene() refuses a positive range)
    if (data.lubrication_range > 0 ||
        (dim == 3 && data.lubrication_range < 0 && !phases))
      {
        lubrication =
          std::make_unique<LubricationLoads<dim>>(dem.solver().walls(),
                                                  data.flow.viscosity);
        dem.solver().add_load_source(*lubrication);
      }
    if (data.repulsion_range > 0)
      {
        check_input(geometry->gravity.norm() > 0,
                    "parameter 'Coupled scene/repulsion range'",
                    to_string(data.repulsion_range),
                    "0 without gravity (the repulsion's strength is given "
                    "in buoyant weights)");
        repulsion =
          std::make_unique<RepulsionLoads<dim>>(dem.solver().walls(),
                                                data.repulsion_strength,
                                                data.flow.density,
                                                geometry->gravity);
        dem.solver().add_load_source(*repulsion);
      }
    held = std::make_unique<HeldLoads<dim>>(comm, geometry->gravity);
    dem.solver().add_load_source(*held);
    if (reader)
      load_checkpoint(*reader);
  }



  template <int dim>
  void
  CoupledProblem<dim>::load_checkpoint(CheckpointReader &reader)
  {
    dem.load_state(reader);
    Flow::FlowTimeHistory levels;
    levels.time     = reader.get_double("flow_time");
    levels.last_dt  = reader.get_double("flow_last_dt");
    levels.have_old = reader.get_unsigned("have_old") == 1;
    flow.setup_from_serialization(levels);
    if (phases)
      phases->load(reader, flow);
    step              = reader.get_unsigned("flow_step");
    last_dt           = reader.get_double("last_dt");
    last_substeps     = reader.get_unsigned("last_substeps");
    last_iterations   = reader.get_unsigned("last_iterations");
    restored_levels   = reader.get_unsigned("particle_levels");
    travel            = reader.get_double("refinement_travel");
    adapted_particles = reader.get_unsigned("adapted_particles");
    // the flow-step histories: on the writer's ranks each rank's own (a
    // particle that changed rank in the last sub-steps starts with fewer
    // levels, as it would have), on others every rank reads all
    const auto take = [&](const unsigned int r) {
      reader.parse_part("flow_step_history", r, [&](const std::string &bytes) {
        history.read(bytes);
      });
    };
    if (reader.n_ranks() == Utilities::MPI::n_mpi_processes(comm))
      take(Utilities::MPI::this_mpi_process(comm));
    else
      for (unsigned int r = 0; r < reader.n_ranks(); ++r)
        take(r);
    reader.check_all();
    restarted = true;
  }



  template <int dim>
  bool
  CoupledProblem<dim>::checkpoint_due(const bool final)
  {
    return data.dem.checkpoint.interval > 0 &&
           (checkpoint_clock.due(dem.time(),
                                 last_dt > 0 ? last_dt : data.flow_time_step) ||
            final);
  }



  template <int dim>
  void
  CoupledProblem<dim>::save()
  {
    SectionTimer::Scope scope(&timer, "checkpoint");
    CheckpointWriter    writer(checkpoints, step, kind(), dim, comm);
    dem.save_state(writer);
    const Flow::FlowTimeHistory levels = flow.time_history();
    writer.set("flow_time", levels.time);
    writer.set("flow_last_dt", levels.last_dt);
    writer.set("have_old", static_cast<unsigned long>(levels.have_old));
    writer.set("flow_step", step);
    writer.set("degree", 2ul);
    writer.set("liquid", static_cast<unsigned long>(phases ? 1 : 0));
    // the uniform mesh's cells (the particle levels come on top)
    writer.set("flow_cells",
               mesh.n_global_coarse_cells() *
                 std::pow(2., dim * data.refinements));
    writer.set("particle_levels", static_cast<unsigned long>(particle_levels));
    writer.set("refinement_travel", travel);
    writer.set("adapted_particles", adapted_particles);
    writer.set("last_dt", last_dt);
    writer.set("last_substeps", static_cast<unsigned long>(last_substeps));
    writer.set("last_iterations", static_cast<unsigned long>(last_iterations));
    writer.write_part("flow_step_history",
                      [&](std::ostream &out) { history.write(out); });
    flow.prepare_serialization();
    if (phases)
      phases->save(writer);
    save_mesh(writer, mesh);
    writer.commit(data.dem.checkpoint.keep);
  }



  template <int dim>
  TimeControl
  CoupledProblem<dim>::time_control() const
  {
    return TimeControl(data.dem.time.start_time,
                       data.dem.time.end_time,
                       EndTimeRule::shorten_last);
  }



  template <int dim>
  void
  CoupledProblem<dim>::start()
  {
    dem.start();
    if (wall_solids)
      wall_solids->set_time(dem.time());
    setup_particle_refinement();
    {
      SectionTimer::Scope scope(&timer, "flow setup");
      if (!restarted)
        {
          if (particle_levels > 0)
            adapt_mesh(false);
          flow.setup();
          if (data.shear_rate != 0)
            flow.set_initial_velocity(*geometry->inflow(), dem.time());
          if (phases)
            phases->setup(flow);
        }
      exchange.set_flow_regions(Flow::cell_region_boxes(mesh));
    }
    domain_volume       = GridTools::volume(mesh);
    const double dem_dt = dem.time_step().time_step;
    if (!restarted)
      last_substeps = static_cast<unsigned int>(
        std::ceil(data.flow_time_step / dem_dt * (1 - 1e-12)));
    log << "Coupling\n"
        << "  flow mesh: " << mesh.n_global_active_cells()
        << " cells (Q2/Q1), h = " << flow.cell_size() << " m; boundaries: ";
    for (const auto id : geometry->walls)
      log << id << " ";
    if (!geometry->walls.empty())
      log << "no slip";
    if (!geometry->inflow_ids.empty())
      {
        for (const auto id : geometry->inflow_ids)
          log << " " << id;
        log << " sheared, u = (" << data.shear_rate
            << " (y - y_c), 0), the fluid starting in that Couette flow";
      }
    if (!geometry->periodic_directions.empty())
      log << ", periodic directions " << data.dem.periodic_directions;
    if (wall_solids)
      log << "; the DEM's walls are solids of the flow, at the end of each "
             "flow step";
    if (phases)
      {
        log << "\n  liquid below " << data.liquid.level << " m: rho "
            << data.liquid.density << " kg/m^3, mu " << data.liquid.viscosity
            << " Pa s; gas above: rho " << data.flow.density << ", mu "
            << data.flow.viscosity << "; surface tension "
            << data.liquid.surface_tension << " N/m; level set of degree "
            << data.level_set.degree << "; penalty "
            << Flow::penalty_description(data.flow.penalty)
            << "; particle/liquid density ratio";
        for (const auto &m : data.dem.materials)
          log << " " << m.density / data.liquid.density;
      }
    else
      {
        log << "\n  fluid: rho " << data.flow.density << " kg/m^3, mu "
            << data.flow.viscosity << " Pa s, penalty "
            << Flow::penalty_description(data.flow.penalty)
            << "; particle/fluid density ratio";
        for (const auto &m : data.dem.materials)
          log << " " << m.density / data.flow.density;
      }
    log << "\n  flow time step " << data.flow_time_step << " s, DEM time step "
        << dem_dt << " s: " << last_substeps
        << " DEM sub-steps per flow step; inner fluid inertia "
        << (data.inner_fluid_inertia ? "on" : "off")
        << ", virtual mass coefficient " << virtual_mass
        << "; damping mass where the fluid's response to a particle's "
           "velocity is too stiff for the explicit exchange\n";
    if (data.gap_relief > 0)
      describe_gap_relief();
    {
      // particles resolved by only a few cells: their load is measurably
      // off (doc/coupling.md, doc/flow_solver.md)
      const double smallest = smallest_radius();
      const double h        = flow.cell_size();
      if (std::isfinite(smallest) && smallest < 4 * h)
        log << "  note: the smallest particle (radius " << smallest
            << " m) spans " << smallest / h
            << " cells per radius; at 3.2 (6.4) cells per radius the drag "
               "of a sphere array is 5.5% (2.7%) low: refine the flow mesh "
               "where the loads must be accurate\n";
    }
    if (lubrication)
      describe_lubrication(dem_dt);
    if (repulsion)
      describe_repulsion(dem_dt);
    if (restarted)
      log << "  restarted from " << checkpoints << " at t = " << dem.time()
          << " s, flow step " << step << "\n";
    std::vector<std::string> columns = {"time",
                                        "step",
                                        "dem_substeps",
                                        "flow_iterations",
                                        "fluid_kinetic_energy",
                                        "fluid_max_velocity",
                                        "particles"};
    for (int d = 0; d < dim; ++d)
      columns.push_back("hydrodynamic_force_" + std::string(1, "xyz"[d]));
    columns.push_back("largest_damping_mass_coefficient");
    columns.push_back("obstacle_courant_number");
    columns.push_back("largest_hydrodynamic_force_over_weight");
    // the momentum balance of the whole system (doc/coupling.md)
    // (with two phases the fluid's momentum int rho u is not summed)
    for (const std::string name :
         {"fluid", "particle", "inner_fluid", "damping_withheld"})
      if (!(phases && name == "fluid"))
        for (int d = 0; d < dim; ++d)
          columns.push_back(name + "_momentum_" + std::string(1, "xyz"[d]));
    if (phases)
      columns.push_back("liquid_volume");
    const std::string file = data.dem.output.directory + "/coupling.csv";
    if (root)
      {
        if (restarted)
          csv.resume(file, columns, dem.time());
        else
          csv.open(file, columns);
      }
    const double start_time = data.dem.time.start_time;
    checkpoint_clock = OutputClock(start_time + data.dem.checkpoint.interval,
                                   data.dem.checkpoint.interval);
    if (restarted)
      {
        frames.resume(dem.time());
        checkpoint_clock.due(dem.time(), last_dt);
      }
    else
      postprocess(false);
  }



  template <int dim>
  std::vector<RigidBodyState<dim>>
  CoupledProblem<dim>::owned_states()
  {
    const auto                      &p = dem.solver().particles();
    const unsigned int               n = p.n_owned();
    std::vector<RigidBodyState<dim>> states(n);
    ids.resize(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        states[i].id               = p.id[i];
        states[i].centre           = p.position[i];
        states[i].radius           = p.radius[i];
        states[i].velocity         = p.velocity[i];
        states[i].angular_velocity = p.angular_velocity[i];
        ids[i]                     = p.id[i];
      }
    return states;
  }



  template <int dim>
  double
  CoupledProblem<dim>::smallest_radius() const
  {
    const auto &p        = dem.solver().particles();
    double      smallest = std::numeric_limits<double>::infinity();
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      smallest = std::min(smallest, p.radius[i]);
    return Utilities::MPI::min(smallest, comm);
  }



  template <int dim>
  void
  CoupledProblem<dim>::advance(const double dt)
  {
    const double t0      = dem.time();
    double       fastest = 0;
    {
      // the sections of the step one after another: the cost split of
      // benchmarks/run_coupled_cost.sh
      std::optional<SectionTimer::Scope> section;
      const auto                         enter = [&](const char *name) {
        section.reset();
        section.emplace(&timer, name);
      };
      if (particle_levels > 0)
        {
          const unsigned long n = Utilities::MPI::sum<unsigned long>(
            dem.solver().particles().n_owned(),
            comm);
          if (travel >= 0.5 * refinement_margin || n != adapted_particles)
            {
              enter("mesh adaptation");
              adapt_mesh(true);
            }
        }
      if (phases)
        {
          // the interface moves with the flow of the last step
          enter("level set");
          phases->advance(dt, flow);
          if (phases->last_substeps() != level_set_substeps)
            log << "  t = " << t0 << " s: " << phases->last_substeps()
                << " level-set sub-steps per flow step (was "
                << level_set_substeps << ")\n";
          level_set_substeps = phases->last_substeps();
        }
      enter("exchange");
      const auto states = owned_states();
      check_resolution();
      // cells a particle crosses in this step at its present speed
      for (const auto &state : states)
        fastest = std::max(fastest, state.velocity.norm());
      obstacle_courant =
        Utilities::MPI::max(fastest, comm) * dt / flow.cell_size();
      if (obstacle_courant > 1 && !courant_reported)
        {
          log << "  warning: at t = " << t0 << " s a particle crosses "
              << obstacle_courant
              << " cells in one flow step: its mask jumps and its load "
                 "loses accuracy; keep 'Coupled scene/flow time step' below "
              << dt / obstacle_courant << " s\n";
          courant_reported = true;
        }
      // the particles and their images across periodic faces
      auto bodies = states;
      {
        const auto images =
          geometry->periodic_images(states, relief_reach(), image_origin);
        bodies.insert(bodies.end(), images.begin(), images.end());
      }
      if (wall_solids)
        wall_solids->set_time(t0 + dt);
      flow.set_obstacles(exchange.distribute(bodies, relief_reach()));
      // the inner fluid's momentum at the levels of the flow's BDF2 step,
      // all on the masks of this step, so that its rate is the one the
      // penalty imposes on that fluid (BDF1 for the first step)
      const auto          levels = flow.time_history();
      InnerMomentumLevels inner;
      inner.bdf2     = levels.have_old && levels.last_dt > 0;
      const double w = inner.bdf2 ? dt / levels.last_dt : 0.;
      if (inner.bdf2)
        {
          inner.c0 = (1 + 2 * w) / (1 + w);
          inner.c1 = 1 + w;
          inner.c2 = w * w / (1 + w);
        }
      enter("load integrals");
      if (data.inner_fluid_inertia)
        {
          inner.at_n = flow.obstacle_partial_loads();
          if (inner.bdf2)
            inner.at_n1 =
              flow.obstacle_partial_loads(&flow.previous_solution());
        }
      // the first flow step of a run under gravity probes the fluid's
      // response to the particles' velocity (one more solve), so that a
      // stiff one (unresolved gaps) has its damping mass from the start
      const bool probe =
        step == 0 && !restarted && geometry->gravity.norm() > 0;
      std::vector<RigidBodyLoad<dim>> probed;
      enter("flow solve");
      try
        {
          if (probe)
            {
              flow.prepare_step(dt);
              probed          = probe_loads(bodies, inner, dt);
              last_iterations = flow.solve_step().iterations;
              flow.commit_step();
            }
          else
            last_iterations = flow.advance(dt).iterations;
        }
      catch (const SimulationError &e)
        {
          throw SimulationError(
            std::string(e.what()) + " In this coupled step (flow time step " +
            to_string(dt) + " s) the fastest particle crossed " +
            to_string(obstacle_courant) + " cells" +
            (obstacle_courant > 1 ?
               ": reduce 'Coupled scene/flow time step' to at most " +
                 to_string(dt / obstacle_courant) +
                 " s, so that no particle crosses more than one cell per "
                 "step." :
               "; particles in contact with walls or each other also "
               "stiffen the system: a shorter 'Coupled scene/flow time "
               "step' helps there too."));
        }
      enter("load integrals");
      auto partial = flow.obstacle_partial_loads();
      enter("exchange");
      loads         = particle_loads(std::move(partial), inner, dt);
      const auto &p = dem.solver().particles();
      // particles that changed rank in the last sub-steps take their flow
      // step history along
      history.hand_over(comm,
                        [&p](const BodyId id) { return p.find(id) >= 0; });
      std::vector<HeldLoad<dim>>  to_hold(loads.size());
      std::vector<Tensor<1, dim>> velocities(loads.size()),
        forces(loads.size());
      std::vector<double>             masses(loads.size());
      std::vector<AngularVector<dim>> spins(loads.size());
      largest_damping      = 0;
      largest_load_ratio   = 0;
      inner_fluid_momentum = Tensor<1, dim>();
      damping_withheld     = Tensor<1, dim>();
      for (std::size_t i = 0; i < loads.size(); ++i)
        {
          // 2D: the DEM's disks have a thickness (their diameter if none)
          const double r = p.radius[i];
          if (geometry->gravity.norm() > 0)
            largest_load_ratio =
              std::max(largest_load_ratio,
                       loads[i].force.norm() * p.inverse_mass[i] /
                         geometry->gravity.norm());
          const double depth =
            p.disk_thickness() > 0 ? p.disk_thickness() : 2 * r;
          // the acceleration the flow step saw: its BDF formula applied to
          // the obstacle velocities of this and the earlier steps
          to_hold[i].load                 = loads[i];
          const Tensor<1, dim>     &v     = p.velocity[i];
          const AngularVector<dim> &omega = p.angular_velocity[i];
          const auto               *past  = history.find(ids[i]);
          if (past)
            {
              // the momentum the damping mass of the last step kept from
              // the particle without the fluid giving it: D (v^n - v^{n-1})
              damping_withheld += past->damping_mass * (v - past->velocity[0]);
              to_hold[i].reference_acceleration =
                (inner.c0 * v - inner.c1 * past->velocity[0] +
                 inner.c2 * past->velocity[1]) /
                dt;
              to_hold[i].reference_angular_acceleration =
                (inner.c0 * omega - inner.c1 * past->angular_velocity[0] +
                 inner.c2 * past->angular_velocity[1]) /
                dt;
            }
          const double volume = dim == 3 ? 4. / 3. * numbers::PI * r * r * r :
                                           numbers::PI * r * r * depth;
          const double rho_V  = mask_density[i] * volume;
          inner_fluid_momentum += rho_V * v;
          to_hold[i].virtual_mass = virtual_mass * rho_V;
          // the displaced fluid's moment of inertia: a sphere's 2/5 M R^2,
          // a disk's 1/2 M R^2
          to_hold[i].virtual_inertia =
            virtual_mass * rho_V * (dim == 3 ? 0.4 : 0.5) * r * r;
          const double largest = rho_V * dt / flow.penalty_time();
          to_hold[i].damping_mass =
            probe ? FlowStepHistory<dim>::response_damping_mass(
                      1. / p.inverse_mass[i],
                      to_hold[i].virtual_mass,
                      probed[i].force - loads[i].force,
                      geometry->gravity * dt,
                      dt,
                      largest) :
                    history.damping_mass(ids[i],
                                         1. / p.inverse_mass[i],
                                         to_hold[i].virtual_mass,
                                         v,
                                         loads[i].force,
                                         geometry->gravity,
                                         dt,
                                         largest);
          velocities[i]   = v;
          spins[i]        = omega;
          forces[i]       = loads[i].force;
          masses[i]       = to_hold[i].damping_mass;
          largest_damping = std::max(largest_damping, masses[i] / rho_V);
        }
      // this step becomes the history of the next
      history.advance(ids, velocities, spins, forces, masses);
      largest_damping    = Utilities::MPI::max(largest_damping, comm);
      largest_load_ratio = Utilities::MPI::max(largest_load_ratio, comm);
      if (largest_damping > 2 * largest_reported)
        {
          log << "  t = " << t0 + dt << " s: damping mass up to "
              << largest_damping
              << " rho_f V (a stiff response of the fluid to a particle's "
                 "velocity, such as an unresolved gap to a wall or another "
                 "particle)\n";
          largest_reported = largest_damping;
        }
      held->set(ids, to_hold);
      dem.solver().refresh_external_loads();
    }
    {
      SectionTimer::Scope scope(&timer, "DEM sub-steps");
      const unsigned int  n = dem.advance_to(t0 + dt);
      if (n != last_substeps)
        log << "  t = " << dem.time() << " s: " << n
            << " DEM sub-steps per flow step (was " << last_substeps << ")\n";
      last_substeps = n;
    }
    if (particle_levels > 0)
      {
        // the farthest a particle can have gone since the adaptation
        const auto &p = dem.solver().particles();
        for (unsigned int i = 0; i < p.n_owned(); ++i)
          fastest = std::max(fastest, p.velocity[i].norm());
        travel += Utilities::MPI::max(fastest, comm) * dt;
      }
    last_dt = dt;
    ++step;
  }



  template <int dim>
  void
  CoupledProblem<dim>::finish()
  {
    dem.finish();
    log << "  flow steps: " << step;
    if (particle_levels > 0)
      log << "; mesh adapted " << mesh_changes << " times, "
          << mesh.n_global_active_cells() << " cells at the end";
    log << "\n";
    timer.print_summary(log, comm);
  }



  template <int dim>
  void
  run_coupled_scene(const CoupledSceneData      &data,
                    std::ostream                &log,
                    const MPI_Comm               comm,
                    const std::function<void()> &before_output)
  {
    CoupledProblem<dim> problem(data, log, comm);
    check_time_stepping(problem);
    if (before_output)
      before_output();
    run_time_loop(problem, log, data.dem.output.progress_interval);
  }



  template class CoupledProblem<2>;
  template class CoupledProblem<3>;
  template void
  run_coupled_scene<2>(const CoupledSceneData &,
                       std::ostream &,
                       const MPI_Comm,
                       const std::function<void()> &);
  template void
  run_coupled_scene<3>(const CoupledSceneData &,
                       std::ostream &,
                       const MPI_Comm,
                       const std::function<void()> &);
} // namespace MeltDEM::Coupling
