#include <meltdem/core/atomic_file.h>
#include <meltdem/io/particle_vtu_writer.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <ostream>

namespace MeltDEM::IO
{
  namespace
  {
    /// base64 of (uint32 byte count, data), the VTK "binary" inline format.
    void
    write_base64_block(std::ostream       &out,
                       const void         *data,
                       const std::uint32_t bytes)
    {
      static const char table[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
      std::vector<unsigned char> raw(4 + bytes);
      std::memcpy(raw.data(), &bytes, 4);
      if (bytes > 0)
        std::memcpy(raw.data() + 4, data, bytes);
      std::string encoded;
      encoded.reserve((raw.size() + 2) / 3 * 4);
      for (std::size_t i = 0; i < raw.size(); i += 3)
        {
          const unsigned int b0 = raw[i];
          const unsigned int b1 = i + 1 < raw.size() ? raw[i + 1] : 0;
          const unsigned int b2 = i + 2 < raw.size() ? raw[i + 2] : 0;
          encoded += table[b0 >> 2];
          encoded += table[((b0 & 3) << 4) | (b1 >> 4)];
          encoded +=
            i + 1 < raw.size() ? table[((b1 & 15) << 2) | (b2 >> 6)] : '=';
          encoded += i + 2 < raw.size() ? table[b2 & 63] : '=';
        }
      out << encoded;
    }

    template <typename T>
    void
    write_array(std::ostream         &out,
                const char           *type,
                const char           *name,
                const unsigned int    components,
                const std::vector<T> &data)
    {
      out << "        <DataArray type=\"" << type << "\" Name=\"" << name
          << "\" NumberOfComponents=\"" << components
          << "\" format=\"binary\">\n          ";
      write_base64_block(out, data.data(), data.size() * sizeof(T));
      out << "\n        </DataArray>\n";
    }

  } // namespace



  template <int dim>
  ParticleVTUWriter<dim>::ParticleVTUWriter(const std::string &directory,
                                            const std::string &base_name,
                                            const MPI_Comm     comm)
    : directory(directory)
    , base_name(base_name)
    , comm(comm)
    , series(directory + "/" + base_name + ".pvd")
  {
  }



  template <int dim>
  void
  ParticleVTUWriter<dim>::write(const ParticleFields<dim>       &p,
                                const std::vector<unsigned int> &contacts,
                                const double                     time)
  {
    const unsigned int n    = p.n;
    int                rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    char name[64];
    std::snprintf(name, sizeof(name), "_%05u", series.size());
    const std::string frame = base_name + name;
    const std::string file =
      size == 1 ? frame + ".vtu" : frame + "." + std::to_string(rank) + ".vtu";

    std::vector<double> points(3 * n), radius(n), velocity(3 * n), omega(3 * n),
      force(3 * n), torque(3 * n);
    std::vector<std::uint64_t> ids(n);
    std::vector<std::int32_t>  material(n), n_contacts(n), connectivity(n),
      offsets(n);
    std::vector<std::uint8_t> types(n, 1); // VTK_VERTEX
    for (unsigned int i = 0; i < n; ++i)
      {
        const Tensor<1, 3> x = to_3d(Tensor<1, dim>(p.position[i]));
        const Tensor<1, 3> v = to_3d(p.velocity[i]);
        const Tensor<1, 3> w = to_3d(p.angular_velocity[i]);
        const Tensor<1, 3> f = to_3d(p.force[i]);
        const Tensor<1, 3> t = to_3d(p.torque[i]);
        for (int d = 0; d < 3; ++d)
          {
            points[3 * i + d]   = x[d];
            velocity[3 * i + d] = v[d];
            omega[3 * i + d]    = w[d];
            force[3 * i + d]    = f[d];
            torque[3 * i + d]   = t[d];
          }
        radius[i]       = p.radius[i];
        ids[i]          = p.id[i];
        material[i]     = p.material[i];
        n_contacts[i]   = i < contacts.size() ? contacts[i] : 0;
        connectivity[i] = i;
        offsets[i]      = i + 1;
      }

    write_file_atomically(directory + "/" + file, [&](std::ostream &out) {
      out
        << "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt32\">\n  <UnstructuredGrid>\n"
        << "    <FieldData>\n";
      {
        std::vector<double> t(1, time);
        write_array(out, "Float64", "TIME", 1, t);
      }
      out << "    </FieldData>\n    <Piece NumberOfPoints=\"" << n
          << "\" NumberOfCells=\"" << n << "\">\n      <Points>\n";
      write_array(out, "Float64", "Points", 3, points);
      out << "      </Points>\n      <Cells>\n";
      write_array(out, "Int32", "connectivity", 1, connectivity);
      write_array(out, "Int32", "offsets", 1, offsets);
      write_array(out, "UInt8", "types", 1, types);
      out
        << "      </Cells>\n      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
      write_array(out, "UInt64", "id", 1, ids);
      write_array(out, "Float64", "radius", 1, radius);
      write_array(out, "Int32", "material", 1, material);
      write_array(out, "Float64", "velocity", 3, velocity);
      write_array(out, "Float64", "angular_velocity", 3, omega);
      write_array(out, "Float64", "force", 3, force);
      write_array(out, "Float64", "torque", 3, torque);
      write_array(out, "Int32", "contacts", 1, n_contacts);
      out
        << "      </PointData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    });
    if (size > 1)
      {
        MPI_Barrier(comm); // all pieces exist before the .pvtu names them
        if (rank == 0)
          write_file_atomically(
            directory + "/" + frame + ".pvtu",
            [&](std::ostream &out) {
              out
                << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"0.1\" "
                   "byte_order=\"LittleEndian\" header_type=\"UInt32\">\n  <PUnstructuredGrid GhostLevel=\"0\">\n"
                   "    <PPoints><PDataArray type=\"Float64\" NumberOfComponents=\"3\"/></PPoints>\n"
                   "    <PPointData Scalars=\"radius\" Vectors=\"velocity\">\n"
                   "      <PDataArray type=\"UInt64\" Name=\"id\"/>\n"
                   "      <PDataArray type=\"Float64\" Name=\"radius\"/>\n"
                   "      <PDataArray type=\"Int32\" Name=\"material\"/>\n"
                   "      <PDataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"/>\n"
                   "      <PDataArray type=\"Float64\" Name=\"angular_velocity\" NumberOfComponents=\"3\"/>\n"
                   "      <PDataArray type=\"Float64\" Name=\"force\" NumberOfComponents=\"3\"/>\n"
                   "      <PDataArray type=\"Float64\" Name=\"torque\" NumberOfComponents=\"3\"/>\n"
                   "      <PDataArray type=\"Int32\" Name=\"contacts\"/>\n"
                   "    </PPointData>\n";
              for (int r = 0; r < size; ++r)
                out << "    <Piece Source=\"" << frame << "." << r
                    << ".vtu\"/>\n";
              out << "  </PUnstructuredGrid>\n</VTKFile>\n";
            });
      }
    series.add(time, size == 1 ? file : frame + ".pvtu");
    if (rank == 0)
      series.write();
  }



  template <int dim>
  void
  ParticleVTUWriter<dim>::resume(const double time)
  {
    series.resume(time);
  }



  template class ParticleVTUWriter<2>;
  template class ParticleVTUWriter<3>;
} // namespace MeltDEM::IO
