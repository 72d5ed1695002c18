// The same dynamic scene on 1 and 2 ranks (and the same expected output):
// a simple-cubic block of spheres, all in contact (0.1% overlap), with
// friction, viscous rolling resistance and small random relative motion,
// drifts at 0.5 m/s across the cut between the two ranks' boxes while its
// contacts (and their tangential springs) persist; periodic in y (the block
// spans the period), a floor below and gravity. Rank 0 writes
// totals and the final state of selected particles with 10 digits; 1 and 2
// ranks must agree to round-off (numdiff -r 1e-8 -a 1e-12).
// numdiff: -r 1e-8 -a 1e-12
#include <meltdem/dem/dem_solver.h>
#include <meltdem/dem/time_step.h>

#include <deal.II/base/mpi.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>

using namespace MeltDEM;
using namespace MeltDEM::DEM;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                           comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;

  MaterialData m;
  m.youngs_modulus = 1e7;
  m.poisson_ratio  = 0.3;
  m.density        = 2500;
  MaterialPairData pair;
  pair.restitution      = 0.5;
  pair.sliding_friction = 0.4;
  pair.rolling_friction = 1e-4;
  ContactModelData model;
  model.rolling_resistance = RollingResistanceModel::viscous;
  const ContactProperties properties({m}, {{pair}}, model);

  DEMSolverSettings<3> settings;
  settings.gravity[2]         = -9.81;
  settings.use_domain         = true;
  settings.domain.lower       = Point<3>(-0.01, 0, -0.001);
  settings.domain.upper       = Point<3>(0.03, 6 * 0.999e-3, 0.02);
  settings.domain.periodic[1] = true;
  settings.skin               = 1e-4;
  DEMSolver<3> solver(properties, settings, 0, comm);
  solver.add_wall(
    std::make_unique<PlaneWall<3>>(Point<3>(), Tensor<1, 3>({0, 0, 1}), 0));

  // a cubic lattice cloud (jittered, polydisperse, compressed by 0.2%) on rank
  // 0
  if (root)
    {
      std::mt19937                           rng(5);
      std::uniform_real_distribution<double> u(-1, 1);
      const double                           a  = 0.999e-3; // lattice spacing
      ParticleId                             id = 0;
      for (int k = 0; k < 8; ++k)
        for (int j = 0; j < 6; ++j)
          for (int i = 0; i < 8; ++i)
            {
              const double       r = 0.5e-3;
              const Point<3>     x(-0.004 + (i + 0.5) * a,
                               (j + 0.5) * a,
                               0.0004995 + k * a);
              const Tensor<1, 3> v(
                {0.5 + 0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)});
              solver.particles().add(id++, x, r, 2500, 0, v);
            }
    }
  const double dt = 2e-6;
  solver.initialize();
  for (int step = 0; step < 4000; ++step)
    solver.step(dt);

  const auto s = solver.statistics();
  // not compared: how the particles are spread over the ranks
  std::cerr << "rank " << dealii::Utilities::MPI::this_mpi_process(comm) << ": "
            << solver.particles().n_owned() << " owned, "
            << solver.particles().size() - solver.particles().n_owned()
            << " ghosts\n";

  // final state of some particles, gathered by id
  std::vector<std::vector<double>> rows;
  const auto                      &p = solver.particles();
  for (unsigned int i = 0; i < p.n_owned(); ++i)
    if (p.id[i] % 37 == 0)
      rows.push_back({double(p.id[i]),
                      p.position[i][0],
                      p.position[i][1],
                      p.position[i][2],
                      p.velocity[i][0],
                      p.angular_velocity[i][1]});
  const auto gathered = dealii::Utilities::MPI::gather(comm, rows, 0);
  if (root)
    {
      std::vector<std::vector<double>> all;
      for (const auto &part : gathered)
        all.insert(all.end(), part.begin(), part.end());
      std::sort(all.begin(), all.end());
      std::ofstream out("output");
      char          line[256];
      std::snprintf(line,
                    sizeof(line),
                    "particles %u\ncontacts %u wall contacts %u\n",
                    s.n_particles,
                    s.n_pair_contacts,
                    s.n_wall_contacts);
      out << line;
      std::snprintf(line,
                    sizeof(line),
                    "kinetic energy %.10e %.10e\nelastic energy %.10e\n",
                    s.translational_kinetic_energy,
                    s.rotational_kinetic_energy,
                    s.elastic_energy);
      out << line;
      std::snprintf(line,
                    sizeof(line),
                    "momentum %.10e %.10e %.10e\n",
                    s.linear_momentum[0],
                    s.linear_momentum[1],
                    s.linear_momentum[2]);
      out << line;
      for (const auto &r : all)
        {
          std::snprintf(
            line,
            sizeof(line),
            "particle %4.0f x %.10e %.10e %.10e vx %.10e wy %.10e\n",
            r[0],
            r[1],
            r[2],
            r[3],
            r[4],
            r[5]);
          out << line;
        }
    }
  return 0;
}
