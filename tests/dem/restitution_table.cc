// Measured restitution over input restitution for e in {0.1, ..., 1}, both
// normal-force models, sphere-sphere and sphere-plane, 2D and 3D, with the
// default automatic time step (t_c/100 at the impact speed). The expected
// output holds the ratio 1 for every case: the test asserts |e_measured/e - 1|
// <= 1% (numdiff tolerance below). numdiff: -a 1e-2
#include <meltdem/dem/binary_impact.h>
#include <meltdem/dem/particle_store.h>
#include <meltdem/dem/time_step.h>

#include <deal.II/base/mpi.h>

#include <cstdio>
#include <fstream>

using namespace MeltDEM;
using namespace MeltDEM::DEM;

template <int dim>
void
table(std::ostream &out, const NormalForceModel model)
{
  for (const double e : {0.1, 0.3, 0.5, 0.7, 0.9, 1.0})
    for (const double r1 : {1e-3, 0.})
      {
        MaterialData m;
        m.youngs_modulus = 5e7;
        m.poisson_ratio  = 0.25;
        m.density        = 4400;
        MaterialPairData pair;
        pair.restitution = e;
        ContactModelData data;
        data.normal_force = model;
        const ContactProperties properties({m}, {{pair}}, data);
        ParticleStore<dim>      store;
        store.add(0, Point<dim>(), 1e-3, m.density, 0);
        store.add(1, Point<dim>(), 1e-3, m.density, 0);
        const double dt =
          hertz_contact_time(store, properties, {}, 1.0, MPI_COMM_SELF) / 100;
        const auto impact =
          measure_binary_impact<dim>(properties, 1e-3, r1, 1.0, dt);
        char line[128];
        std::snprintf(line,
                      sizeof(line),
                      "%dD %-20s %-6s e = %.1f  e_measured/e = %.3f\n",
                      dim,
                      to_string(model).c_str(),
                      r1 > 0 ? "pair" : "wall",
                      e,
                      impact.restitution / e);
        out << line;
      }
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ofstream                            out("output");
  for (const auto model :
       {NormalForceModel::hertz, NormalForceModel::hertz_non_attractive})
    {
      table<2>(out, model);
      table<3>(out, model);
    }
  return 0;
}
