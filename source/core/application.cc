#include <meltdem/core/application.h>
#include <meltdem/core/atomic_file.h>
#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/dem/dem_scene.h>
#include <meltdem/flow/flow_scene.h>
#include <meltdem/level_set/level_set_scene.h>
#include <meltdem/two_phase/two_phase_scene.h>

#include <deal.II/base/mpi.h>

#include <iostream>
#include <sstream>

#include <unistd.h>

namespace MeltDEM::Core
{
  void
  ProblemData::add_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Problem");
    prm.add_parameter("dimension",
                      dimension,
                      "Space dimension, 2 or 3.",
                      Patterns::Integer(2, 3));
    prm.add_parameter("scene",
                      scene,
                      "Which components the scene builds: dem (particles, "
                      "walls, contacts; no mesh), flow (mesh and "
                      "Navier-Stokes solver with fixed or prescribed "
                      "obstacles; subsections 'Flow scene' and 'Flow') or "
                      "level set (mesh and level set advected by a "
                      "prescribed velocity; 'Level set scene', 'Level set') "
                      "or two phase (flow with density, viscosity and "
                      "surface tension from a level set; 'Two phase scene', "
                      "'Flow', 'Level set').",
                      Patterns::Selection("dem|flow|level set|two phase"));
    prm.leave_subsection();
  }



  namespace
  {
    /// List sizes read in a first pass over the file.
    struct ListSizes
    {
      unsigned int n_materials = 1;
      unsigned int n_walls     = 0;
    };

    ListSizes
    read_list_sizes(const std::string &filename)
    {
      ListSizes        sizes;
      ParameterHandler prm;
      prm.enter_subsection("Materials");
      prm.add_parameter("number of materials",
                        sizes.n_materials,
                        "",
                        Patterns::Integer(1, 255));
      prm.leave_subsection();
      prm.enter_subsection("Walls");
      prm.add_parameter("number of walls",
                        sizes.n_walls,
                        "",
                        Patterns::Integer(0, 1000));
      prm.leave_subsection();
      parse_parameter_file(prm, filename, true);
      return sizes;
    }

    struct AllParameters
    {
      ProblemData                 problem;
      DEM::DEMSceneData           dem;
      Flow::FlowSceneData         flow;
      LevelSet::LevelSetSceneData level_set;
      TwoPhase::TwoPhaseSceneData two_phase;

      void
      declare(ParameterHandler &prm, const ListSizes &sizes)
      {
        problem.add_parameters(prm);
        dem.add_parameters(prm, sizes.n_materials, sizes.n_walls);
        flow.add_parameters(prm);
        level_set.add_parameters(prm);
        two_phase.add_parameters(prm);
      }
    };

    void
    print_usage(std::ostream &out)
    {
      out
        << "usage: meltdem PARAMETER_FILE.prm\n"
           "       meltdem --print-parameters [PARAMETER_FILE.prm]\n"
           "The first runs the scene of the file. The second prints every parameter with\n"
           "its default, allowed values and documentation (for the numbers of materials\n"
           "and walls of the file, if given; else one material and one wall).\n";
    }

    int
    run_scene(const std::string &filename, std::ostream &out)
    {
      const ListSizes  sizes = read_list_sizes(filename);
      ParameterHandler prm;
      AllParameters    parameters;
      parameters.declare(prm, sizes);
      parse_parameter_file(prm, filename);
      parameters.dem.insertion.file =
        resolve_input_path(parameters.dem.insertion.file, filename);

      // the parameters used, beside the results (rank 0)
      const bool        flow      = parameters.problem.scene == "flow";
      const bool        level_set = parameters.problem.scene == "level set";
      const bool        two_phase = parameters.problem.scene == "two phase";
      const std::string directory = flow      ? parameters.flow.directory :
                                    level_set ? parameters.level_set.directory :
                                    two_phase ? parameters.two_phase.directory :
                                                parameters.dem.output.directory;
      const std::string directory_parameter =
        std::string(flow      ? "Flow scene/" :
                    level_set ? "Level set scene/" :
                    two_phase ? "Two phase scene/" :
                                "") +
        "Output/directory";
      const auto save_parameters = [&]() {
        prepare_output_directory(directory,
                                 directory_parameter,
                                 MPI_COMM_WORLD);
        if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
          return;
        write_file_atomically(
          directory + "/parameters.prm",
          [&](std::ostream &o) {
            prm.print_parameters(o, ParameterHandler::OutputStyle::ShortPRM);
          });
      };
      if (flow)
        {
          if (parameters.problem.dimension == 2)
            Flow::run_flow_scene<2>(parameters.flow,
                                    out,
                                    MPI_COMM_WORLD,
                                    save_parameters);
          else
            Flow::run_flow_scene<3>(parameters.flow,
                                    out,
                                    MPI_COMM_WORLD,
                                    save_parameters);
        }
      else if (two_phase)
        {
          // the solvers' subsections are shared with the other scenes
          parameters.two_phase.flow      = parameters.flow.flow;
          parameters.two_phase.level_set = parameters.level_set.level_set;
          if (parameters.problem.dimension == 2)
            TwoPhase::run_two_phase_scene<2>(parameters.two_phase,
                                             out,
                                             MPI_COMM_WORLD,
                                             save_parameters);
          else
            TwoPhase::run_two_phase_scene<3>(parameters.two_phase,
                                             out,
                                             MPI_COMM_WORLD,
                                             save_parameters);
        }
      else if (level_set)
        {
          if (parameters.problem.dimension == 2)
            LevelSet::run_level_set_scene<2>(parameters.level_set,
                                             out,
                                             MPI_COMM_WORLD,
                                             save_parameters);
          else
            LevelSet::run_level_set_scene<3>(parameters.level_set,
                                             out,
                                             MPI_COMM_WORLD,
                                             save_parameters);
        }
      else if (parameters.problem.dimension == 2)
        {
          DEM::DEMScene<2> scene(parameters.dem, out, MPI_COMM_WORLD);
          save_parameters();
          scene.run();
        }
      else
        {
          DEM::DEMScene<3> scene(parameters.dem, out, MPI_COMM_WORLD);
          save_parameters();
          scene.run();
        }
      return 0;
    }
  } // namespace



  namespace
  {
    /**
     * Whether every rank of @p comm reached this call within @p timeout
     * seconds: a non-blocking barrier on @p comm, a communicator used for
     * nothing else, so it cannot be matched against a collective call that
     * the other ranks are waiting in.
     */
    bool
    every_rank_arrives(const MPI_Comm comm, const double timeout)
    {
      MPI_Request request;
      MPI_Ibarrier(comm, &request);
      const double start = MPI_Wtime();
      int          done  = 0;
      while (true)
        {
          MPI_Test(&request, &done, MPI_STATUS_IGNORE);
          if (done != 0 || MPI_Wtime() - start > timeout)
            return done != 0;
          usleep(1000);
        }
    }
  } // namespace



  int
  run_application(int           argc,
                  char        **argv,
                  std::ostream &out_root,
                  std::ostream &err_root)
  {
    // every rank runs the same code; only rank 0 speaks
    std::ostream   discard(nullptr);
    const unsigned rank    = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    const unsigned n_ranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    const bool     root    = rank == 0;
    std::ostream  &out     = root ? out_root : discard;
    MPI_Comm       error_comm;
    MPI_Comm_dup(MPI_COMM_WORLD, &error_comm);

    // An error found by every rank alike (input, a collective check) is
    // reported once by rank 0 with its exit code. One found by some ranks
    // only would leave the others waiting in a collective call: that rank
    // reports it under its number and aborts the run.
    const auto fail = [&](const std::string &title,
                          const std::string &message,
                          const std::string &epilogue,
                          const int          code) {
      if (n_ranks > 1 && !every_rank_arrives(error_comm, 20.))
        {
          err_root << "\nMeltDEM: " << title << " on rank " << rank << " of "
                   << n_ranks << " (the other ranks did not fail)\n  "
                   << message << epilogue << std::endl;
          MPI_Abort(MPI_COMM_WORLD, code);
        }
      if (root)
        err_root << "\nMeltDEM: " << title << "\n  " << message << epilogue
                 << std::endl;
      MPI_Comm_free(&error_comm);
      return code;
    };
    try
      {
        const std::vector<std::string> args(argv + 1, argv + argc);
        std::ostream                  &err = root ? err_root : discard;
        int                            code;
        if (args.empty() || args[0] == "--help" || args[0] == "-h")
          {
            print_usage(args.empty() ? err : out);
            code = args.empty() ? 1 : 0;
          }
        else if (args[0] == "--print-parameters")
          {
            ListSizes sizes;
            sizes.n_walls = 1;
            if (args.size() > 1)
              sizes = read_list_sizes(args[1]);
            ParameterHandler prm;
            AllParameters    parameters;
            parameters.declare(prm, sizes);
            if (args.size() > 1)
              parse_parameter_file(prm, args[1]);
            print_documented_parameters(prm, out);
            code = 0;
          }
        else if (args.size() != 1 || args[0].rfind("-", 0) == 0)
          {
            print_usage(err);
            code = 1;
          }
        else
          code = run_scene(args[0], out);
        MPI_Comm_free(&error_comm);
        return code;
      }
    catch (const InputError &e)
      {
        return fail("input error", e.what(), "\nNothing was run.", 2);
      }
    catch (const SimulationError &e)
      {
        return fail("the simulation stopped", e.what(), "", 3);
      }
    catch (const ExceptionBase &e)
      {
        std::ostringstream info;
        e.print_info(info);
        return fail("error", info.str(), "", 1);
      }
    catch (const std::exception &e)
      {
        return fail("error", e.what(), "", 1);
      }
  }
} // namespace MeltDEM::Core
