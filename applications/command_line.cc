#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>

#include "command_line.h"

#include <deal.II/base/mpi.h>

#include <iostream>
#include <sstream>

#include "scene_registry.h"
#include <unistd.h>

namespace MeltDEM::Application
{
  namespace
  {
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
            SceneParameters  parameters;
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
          {
            run_scene_file(args[0], out, MPI_COMM_WORLD);
            code = 0;
          }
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
} // namespace MeltDEM::Application
