#include <meltdem/core/atomic_file.h>
#include <meltdem/core/mpi_utilities.h>
#include <meltdem/dem/dem_output.h>
#include <meltdem/dem/dem_scene_data.h>

#include <algorithm>

namespace MeltDEM::DEM
{
  namespace
  {
    template <int dim>
    std::vector<std::string>
    history_columns()
    {
      if constexpr (dim == 3)
        return {"time",
                "id",
                "x",
                "y",
                "z",
                "vx",
                "vy",
                "vz",
                "wx",
                "wy",
                "wz",
                "fx",
                "fy",
                "fz",
                "tx",
                "ty",
                "tz"};
      else
        return {"time", "id", "x", "y", "vx", "vy", "w", "fx", "fy", "t"};
    }
  } // namespace



  template <int dim>
  DEMOutput<dim>::DEMOutput(const DEMOutputData           &data,
                            const std::vector<ParticleId> &history_ids,
                            const MPI_Comm                 comm)
    : data(data)
    , history_ids(history_ids)
    , comm(comm)
    , root(Utilities::MPI::this_mpi_process(comm) == 0)
    , vtu(data.directory, data.base_name, comm)
  {
    std::sort(this->history_ids.begin(), this->history_ids.end());
  }



  template <int dim>
  void
  DEMOutput<dim>::open(const DEMSolver<dim> &solver,
                       const double          start_time,
                       const double          restart_time,
                       const double          dt)
  {
    statistics_clock   = OutputClock(start_time, data.statistics_interval);
    history_clock      = OutputClock(start_time, data.history_interval);
    vtu_clock          = OutputClock(start_time, data.particle_interval);
    const bool restart = restart_time > start_time;
    if (restart)
      {
        // what is due at the restart time was written before the checkpoint
        statistics_clock.due(restart_time, dt);
        history_clock.due(restart_time, dt);
        vtu_clock.due(restart_time, dt);
      }
    if (root)
      {
        create_directories(data.directory);
        const std::vector<std::string> statistics_columns = {
          "time",
          "step",
          "dt",
          "particles",
          "kinetic_energy_translational",
          "kinetic_energy_rotational",
          "elastic_energy",
          "gravitational_energy",
          "total_energy",
          "contacts",
          "wall_contacts",
          "max_overlap_over_radius",
          "lost_particles"};
        std::vector<std::string> wall_columns = {"time", "wall", "fx", "fy"};
        if (dim == 3)
          wall_columns.push_back("fz");
        const auto start_file = [&](IO::CSVWriter     &writer,
                                    const std::string &name,
                                    const auto        &columns) {
          if (restart)
            writer.resume(data.directory + "/" + name, columns, restart_time);
          else
            writer.open(data.directory + "/" + name, columns);
        };
        if (data.statistics_interval > 0)
          start_file(statistics, "statistics.csv", statistics_columns);
        if (data.history_interval > 0 && !history_ids.empty())
          start_file(history, "history.csv", history_columns<dim>());
        if (data.statistics_interval > 0 && !solver.walls().empty())
          start_file(wall_csv, "wall_forces.csv", wall_columns);
      }
    if (restart)
      vtu.resume(restart_time);
    MPI_Barrier(comm); // the directory exists before any rank writes into it
  }



  template <int dim>
  void
  DEMOutput<dim>::write(const DEMSolver<dim> &solver,
                        const double          dt,
                        const bool            final,
                        SectionTimer         *timer)
  {
    SectionTimer::Scope scope(timer, "output");
    const double        t = solver.time();
    // final: whatever was not written at this time already (a coupling
    // writes after every sub-step, then once more at the end)
    const auto final_for = [&](const double last) {
      return final && t != last;
    };
    if (data.statistics_interval > 0 &&
        (statistics_clock.due(t, dt) || final_for(statistics_last)))
      {
        statistics_last = t;
        const auto s    = solver.statistics();
        if (root)
          statistics.add_row({t,
                              static_cast<double>(solver.n_steps()),
                              dt,
                              static_cast<double>(s.n_particles),
                              s.translational_kinetic_energy,
                              s.rotational_kinetic_energy,
                              s.elastic_energy,
                              s.gravitational_energy,
                              s.translational_kinetic_energy +
                                s.rotational_kinetic_energy + s.elastic_energy +
                                s.gravitational_energy,
                              static_cast<double>(s.n_pair_contacts),
                              static_cast<double>(s.n_wall_contacts),
                              s.max_overlap_ratio,
                              static_cast<double>(solver.n_lost())});
        std::vector<double> forces;
        for (const auto &f : solver.wall_forces())
          for (int d = 0; d < dim; ++d)
            forces.push_back(f[d]);
        sum_over_ranks(forces, comm);
        if (root)
          for (unsigned int w = 0; w < solver.walls().size(); ++w)
            {
              std::vector<double> row = {t, static_cast<double>(w)};
              for (int d = 0; d < dim; ++d)
                row.push_back(forces[w * dim + d]);
              wall_csv.add_row(row);
            }
      }
    if (data.history_interval > 0 && !history_ids.empty() &&
        (history_clock.due(t, dt) || final_for(history_last)))
      {
        history_last                       = t;
        const auto                      &p = solver.particles();
        std::vector<std::vector<double>> rows;
        for (const ParticleId id : history_ids)
          {
            const int i = p.find(id);
            if (i < 0)
              continue; // elsewhere, or left the domain
            std::vector<double> row = {t, static_cast<double>(id)};
            for (int d = 0; d < dim; ++d)
              row.push_back(p.position[i][d]);
            for (int d = 0; d < dim; ++d)
              row.push_back(p.velocity[i][d]);
            for (int d = 0; d < axial_dim<dim>; ++d)
              row.push_back(p.angular_velocity[i][d]);
            for (int d = 0; d < dim; ++d)
              row.push_back(p.force[i][d]);
            for (int d = 0; d < axial_dim<dim>; ++d)
              row.push_back(p.torque[i][d]);
            rows.push_back(row);
          }
        const auto gathered = Utilities::MPI::gather(comm, rows, 0);
        if (root)
          {
            std::vector<std::vector<double>> all;
            for (const auto &part : gathered)
              all.insert(all.end(), part.begin(), part.end());
            std::sort(all.begin(), all.end(), [](const auto &a, const auto &b) {
              return a[1] < b[1];
            });
            for (const auto &row : all)
              history.add_row(row);
          }
      }
    if (vtu_clock.due(t, dt) ||
        (data.particle_interval > 0 && final_for(vtu_last)))
      {
        vtu_last                  = t;
        const auto             &p = solver.particles();
        IO::ParticleFields<dim> fields{p.n_owned(),
                                       p.id.data(),
                                       p.position.data(),
                                       p.radius.data(),
                                       p.material.data(),
                                       p.velocity.data(),
                                       p.angular_velocity.data(),
                                       p.force.data(),
                                       p.torque.data()};
        vtu.write(fields, solver.contacts_per_particle(), t);
      }
  }



  template class DEMOutput<2>;
  template class DEMOutput<3>;
} // namespace MeltDEM::DEM
