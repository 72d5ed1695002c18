#include <meltdem/core/atomic_file.h>
#include <meltdem/core/exceptions.h>
#include <meltdem/dem/dem_checkpoint.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace MeltDEM::DEM
{
  void
  CheckpointData::add_parameters(ParameterHandler &prm)
  {
    prm.add_parameter("interval",
                      interval,
                      "Simulated time [s] between checkpoints; 0: none.");
    prm.add_parameter(
      "directory",
      directory,
      "Where checkpoints go; empty: <Output/directory>/checkpoints.");
    prm.add_parameter(
      "restart",
      restart,
      "Continue from the latest checkpoint in 'directory' (particles, contact "
      "histories, time, insertion state) instead of inserting particles; the "
      "other parameters must describe the same scene.");
    prm.add_parameter(
      "keep",
      keep,
      "Number of checkpoints kept (older ones are removed), >= 1.");
  }



  namespace
  {
    std::string
    part_name(const unsigned int rank)
    {
      return "part_" + std::to_string(rank);
    }

    void
    write_header(std::ostream &out, const CheckpointHeader &h)
    {
      out.precision(17);
      out << "meltdem_checkpoint 1\n"
          << "dim " << h.dim << "\n"
          << "time " << h.time << "\n"
          << "step " << h.step << "\n"
          << "builds " << h.builds << "\n"
          << "lost " << h.lost << "\n"
          << "ranks " << h.n_ranks << "\n"
          << "next_id " << h.next_id << "\n"
          << "waves_done " << h.waves_done << "\n"
          << "time_step " << h.time_step << "\n";
      for (unsigned int d = 0; d < h.dim; ++d)
        {
          out << "cuts " << d << " " << h.cuts[d].size();
          for (const double c : h.cuts[d])
            out << " " << c;
          out << "\n";
        }
      out << "random_state " << h.random_state << "\n";
    }

    CheckpointHeader
    parse_header(const std::string &file)
    {
      std::ifstream in(file);
      check_input(static_cast<bool>(in),
                  "checkpoint '" + file + "'",
                  "cannot be read",
                  "a complete checkpoint");
      CheckpointHeader h;
      std::string      key;
      int              version = 0;
      in >> key >> version;
      check_input(key == "meltdem_checkpoint" && version == 1,
                  "checkpoint '" + file + "'",
                  "not a MeltDEM checkpoint of format 1",
                  "a checkpoint written by this version of MeltDEM");
      while (in >> key)
        {
          if (key == "dim")
            in >> h.dim;
          else if (key == "time")
            in >> h.time;
          else if (key == "step")
            in >> h.step;
          else if (key == "builds")
            in >> h.builds;
          else if (key == "lost")
            in >> h.lost;
          else if (key == "ranks")
            in >> h.n_ranks;
          else if (key == "next_id")
            in >> h.next_id;
          else if (key == "waves_done")
            in >> h.waves_done;
          else if (key == "time_step")
            in >> h.time_step;
          else if (key == "cuts")
            {
              unsigned int d, n;
              in >> d >> n;
              h.cuts.at(d).resize(n);
              for (auto &c : h.cuts[d])
                in >> c;
            }
          else if (key == "random_state")
            {
              std::getline(in, h.random_state);
              if (!h.random_state.empty() && h.random_state[0] == ' ')
                h.random_state.erase(0, 1);
            }
        }
      return h;
    }
  } // namespace



  template <int dim>
  void
  write_checkpoint(const std::string &directory,
                   DEMSolver<dim>    &solver,
                   CheckpointHeader   header,
                   const unsigned int keep)
  {
    const MPI_Comm     comm = solver.communicator();
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    solver.rebuild();
    header.time    = solver.time();
    header.step    = solver.n_steps();
    header.builds  = solver.contact_detection().n_builds() - 1;
    header.lost    = solver.n_lost();
    header.n_ranks = solver.decomposition().n_ranks();
    header.dim     = dim;
    for (int d = 0; d < dim; ++d)
      header.cuts[d] = solver.decomposition().get_cuts()[d];

    const std::string name      = "checkpoint_" + std::to_string(header.step);
    const std::string temporary = directory + "/" + name + ".tmp";
    if (rank == 0)
      {
        create_directories(directory);
        std::filesystem::remove_all(temporary);
        create_directories(temporary);
      }
    MPI_Barrier(comm);
    write_file_atomically(
      temporary + "/" + part_name(rank),
      [&](std::ostream &out) { solver.write_particles(out); },
      true);
    MPI_Barrier(comm);
    if (rank == 0)
      {
        write_file_atomically(temporary + "/header", [&](std::ostream &out) {
          write_header(out, header);
        });
        std::filesystem::remove_all(directory + "/" + name);
        std::filesystem::rename(temporary, directory + "/" + name);
        write_file_atomically(directory + "/latest",
                              [&](std::ostream &out) { out << name << "\n"; });
        // remove the oldest beyond 'keep'
        std::vector<std::pair<unsigned long, std::string>> existing;
        for (const auto &entry : std::filesystem::directory_iterator(directory))
          {
            const std::string n = entry.path().filename().string();
            if (entry.is_directory() && n.rfind("checkpoint_", 0) == 0 &&
                n.find(".tmp") == std::string::npos)
              existing.emplace_back(std::stoul(n.substr(11)), n);
          }
        std::sort(existing.begin(), existing.end());
        for (std::size_t k = 0; k + std::max(keep, 1u) < existing.size(); ++k)
          std::filesystem::remove_all(directory + "/" + existing[k].second);
      }
    MPI_Barrier(comm);
  }



  template <int dim>
  CheckpointHeader
  read_checkpoint(const std::string &directory, DEMSolver<dim> &solver)
  {
    const MPI_Comm     comm = solver.communicator();
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    std::string        name;
    {
      std::ifstream latest(directory + "/latest");
      check_input(static_cast<bool>(latest >> name),
                  "parameter 'Checkpoint/restart'",
                  "there is no checkpoint in '" + directory +
                    "' (no file 'latest')",
                  "a directory with a checkpoint, or restart = false");
    }
    const std::string      path   = directory + "/" + name;
    const CheckpointHeader header = parse_header(path + "/header");
    check_input(header.dim == dim,
                "checkpoint '" + path + "'",
                "written by a " + std::to_string(header.dim) + "D run",
                "a checkpoint of a " + std::to_string(dim) + "D scene");
    const bool same_ranks = header.n_ranks == solver.decomposition().n_ranks();
    // A part that is missing or damaged is found by the rank reading it
    // only: every rank learns of it and stops with the same message.
    std::string problem;
    const auto  read_part = [&](const unsigned int r) {
      std::ifstream in(path + "/" + part_name(r), std::ios::binary);
      if (!in)
        problem = "part " + std::to_string(r) + " is missing";
      else
        try
          {
            solver.read_particles(in);
          }
        catch (const std::exception &e)
          {
            problem = "part " + std::to_string(r) + ": " + e.what();
          }
    };
    if (same_ranks)
      read_part(rank);
    else if (rank == 0)
      for (unsigned int r = 0; r < header.n_ranks && problem.empty(); ++r)
        read_part(r);
    for (const std::string &found : Utilities::MPI::all_gather(comm, problem))
      check_input(found.empty(),
                  "checkpoint '" + path + "'",
                  found,
                  "a complete checkpoint written by MeltDEM");
    std::array<std::vector<double>, dim> cuts;
    for (int d = 0; d < dim; ++d)
      cuts[d] = header.cuts[d];
    solver.resume(header.time,
                  header.step,
                  header.builds,
                  same_ranks ? &cuts : nullptr);
    solver.set_n_lost(header.lost);

    return header;
  }



  template void
  write_checkpoint<2>(const std::string &,
                      DEMSolver<2> &,
                      CheckpointHeader,
                      const unsigned int);
  template void
  write_checkpoint<3>(const std::string &,
                      DEMSolver<3> &,
                      CheckpointHeader,
                      const unsigned int);
  template CheckpointHeader
  read_checkpoint<2>(const std::string &, DEMSolver<2> &);
  template CheckpointHeader
  read_checkpoint<3>(const std::string &, DEMSolver<3> &);
} // namespace MeltDEM::DEM
