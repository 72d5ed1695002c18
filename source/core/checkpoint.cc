#include <meltdem/core/atomic_file.h>
#include <meltdem/core/checkpoint.h>
#include <meltdem/core/exceptions.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <streambuf>

namespace MeltDEM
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
      "Continue from the latest checkpoint in 'directory' (the complete state "
      "of the run: particles, contact histories, mesh, flow, level set, time) "
      "instead of starting anew; the other parameters must describe the same "
      "scene.");
    prm.add_parameter(
      "keep",
      keep,
      "Number of checkpoints kept (older ones are removed), >= 1.");
  }



  void
  CheckpointData::check(const std::string &section) const
  {
    check_input(interval >= 0 && std::isfinite(interval),
                "parameter '" + section + "/interval'",
                to_string(interval),
                "0 (no checkpoints) or a finite interval > 0 [s]");
    check_input(keep >= 1,
                "parameter '" + section + "/keep'",
                std::to_string(keep),
                "at least 1");
  }



  std::string
  CheckpointData::location(const std::string &output_directory) const
  {
    return directory.empty() ? output_directory + "/checkpoints" : directory;
  }



  std::uint64_t
  checksum(const char *data, const std::size_t size)
  {
    std::uint64_t hash = 0xcbf29ce484222325ULL;
    for (std::size_t i = 0; i < size; ++i)
      {
        hash ^= static_cast<unsigned char>(data[i]);
        hash *= 0x100000001b3ULL;
      }
    return hash;
  }



  namespace
  {
    /// Forwards to a stream buffer and counts and hashes what passes.
    class ChecksumBuffer : public std::streambuf
    {
    public:
      explicit ChecksumBuffer(std::streambuf *sink)
        : sink(sink)
      {
      }

      std::size_t   count = 0;
      std::uint64_t hash  = 0xcbf29ce484222325ULL;

    protected:
      int_type
      overflow(int_type c) override
      {
        if (traits_type::eq_int_type(c, traits_type::eof()))
          return traits_type::not_eof(c);
        const char ch = traits_type::to_char_type(c);
        add(&ch, 1);
        return sink->sputc(ch);
      }

      std::streamsize
      xsputn(const char *s, std::streamsize n) override
      {
        add(s, n);
        return sink->sputn(s, n);
      }

      int
      sync() override
      {
        return sink->pubsync();
      }

    private:
      void
      add(const char *s, const std::streamsize n)
      {
        for (std::streamsize i = 0; i < n; ++i)
          {
            hash ^= static_cast<unsigned char>(s[i]);
            hash *= 0x100000001b3ULL;
          }
        count += n;
      }

      std::streambuf *sink;
    };

    std::string
    hex(const std::uint64_t v)
    {
      char buffer[20];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "%016llx",
                    static_cast<unsigned long long>(v));
      return buffer;
    }

    /// Whether @p name is 'checkpoint_<digits>' (at most 18: a step number
    /// that fits an unsigned long).
    bool
    is_checkpoint_name(const std::string &name)
    {
      const std::string prefix = "checkpoint_";
      return name.size() > prefix.size() && name.size() <= prefix.size() + 18 &&
             name.rfind(prefix, 0) == 0 &&
             std::all_of(name.begin() + prefix.size(), name.end(), [](char c) {
               return std::isdigit(static_cast<unsigned char>(c));
             });
    }

    const char *header_magic = "meltdem_checkpoint";

    /// Whether @p directory holds a header this program wrote.
    bool
    has_meltdem_header(const std::filesystem::path &directory)
    {
      std::ifstream in(directory / "header");
      std::string   magic;
      return static_cast<bool>(in >> magic) && magic == header_magic;
    }

    std::string
    read_file(const std::string &file, bool &ok)
    {
      std::ifstream in(file, std::ios::binary);
      ok = static_cast<bool>(in);
      if (!ok)
        return "";
      std::ostringstream bytes;
      bytes << in.rdbuf();
      return bytes.str();
    }
  } // namespace



  CheckpointWriter::CheckpointWriter(const std::string  &directory,
                                     const unsigned long step,
                                     const std::string  &kind,
                                     const unsigned int  dim,
                                     const MPI_Comm      comm)
    : directory(directory)
    , name("checkpoint_" + std::to_string(step))
    , temporary(directory + "/" + name + ".tmp")
    , kind(kind)
    , dim(dim)
    , comm(comm)
  {
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        create_directories(directory);
        std::filesystem::remove_all(temporary);
        create_directories(temporary);
      }
    MPI_Barrier(comm);
  }



  void
  CheckpointWriter::set(const std::string &key, const std::string &value)
  {
    Assert(key.find_first_of(" \n") == std::string::npos &&
             value.find('\n') == std::string::npos,
           ExcInternalError());
    values[key] = value;
  }



  void
  CheckpointWriter::set(const std::string &key, const double value)
  {
    std::ostringstream text;
    text.precision(17);
    text << value;
    set(key, text.str());
  }



  void
  CheckpointWriter::set(const std::string &key, const unsigned long value)
  {
    set(key, std::to_string(value));
  }



  void
  CheckpointWriter::write_part(
    const std::string                         &part,
    const std::function<void(std::ostream &)> &writer)
  {
    const std::string file =
      part + "_" + std::to_string(Utilities::MPI::this_mpi_process(comm));
    std::size_t   size = 0;
    std::uint64_t sum  = 0;
    write_file_atomically(
      temporary + "/" + file,
      [&](std::ostream &out) {
        ChecksumBuffer buffer(out.rdbuf());
        std::ostream   counted(&buffer);
        writer(counted);
        counted.flush();
        size = buffer.count;
        sum  = buffer.hash;
      },
      true);
    file_lines.push_back("file " + file + " " + std::to_string(size) + " " +
                         hex(sum));
    MPI_Barrier(comm);
  }



  void
  CheckpointWriter::write_shared(
    const std::string                         &file,
    const std::function<void(std::ostream &)> &writer)
  {
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        std::size_t   size = 0;
        std::uint64_t sum  = 0;
        write_file_atomically(
          temporary + "/" + file,
          [&](std::ostream &out) {
            ChecksumBuffer buffer(out.rdbuf());
            std::ostream   counted(&buffer);
            writer(counted);
            counted.flush();
            size = buffer.count;
            sum  = buffer.hash;
          },
          true);
        file_lines.push_back("file " + file + " " + std::to_string(size) + " " +
                             hex(sum));
      }
    MPI_Barrier(comm);
  }



  void
  CheckpointWriter::add_written_files(const std::vector<std::string> &names)
  {
    MPI_Barrier(comm);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      for (const auto &file : names)
        {
          bool              ok    = false;
          const std::string bytes = read_file(temporary + "/" + file, ok);
          AssertThrow(ok,
                      ExcMessage("checkpoint: the file " + file +
                                 " was not written"));
          file_lines.push_back("file " + file + " " +
                               std::to_string(bytes.size()) + " " +
                               hex(checksum(bytes.data(), bytes.size())));
        }
    MPI_Barrier(comm);
  }



  void
  CheckpointWriter::commit(const unsigned int keep)
  {
    const auto all_lines = Utilities::MPI::gather(comm, file_lines, 0);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        write_file_atomically(temporary + "/header", [&](std::ostream &out) {
          out << header_magic << " " << checkpoint_format_version << "\n"
              << "kind " << kind << "\n"
              << "dim " << dim << "\n"
              << "ranks " << Utilities::MPI::n_mpi_processes(comm) << "\n";
          for (const auto &[key, value] : values)
            out << "set " << key << " " << value << "\n";
          for (const auto &lines : all_lines)
            for (const auto &line : lines)
              out << line << "\n";
        });
        const std::string final = directory + "/" + name;
        std::filesystem::remove_all(final);
        std::filesystem::rename(temporary, final);
        write_file_atomically(directory + "/latest",
                              [&](std::ostream &out) { out << name << "\n"; });
        // remove the oldest beyond 'keep', only what this program wrote
        std::vector<std::pair<unsigned long, std::string>> existing;
        for (const auto &entry : std::filesystem::directory_iterator(directory))
          {
            const std::string n = entry.path().filename().string();
            if (entry.is_directory() && is_checkpoint_name(n) &&
                has_meltdem_header(entry.path()))
              existing.emplace_back(std::stoul(n.substr(11)), n);
          }
        std::sort(existing.begin(), existing.end());
        for (std::size_t k = 0; k + std::max(keep, 1u) < existing.size(); ++k)
          if (existing[k].second != name)
            std::filesystem::remove_all(directory + "/" + existing[k].second);
      }
    MPI_Barrier(comm);
  }



  CheckpointReader::CheckpointReader(const std::string &directory,
                                     const std::string &kind,
                                     const unsigned int dim,
                                     const MPI_Comm     comm)
    : comm(comm)
  {
    std::string name;
    {
      std::ifstream latest(directory + "/latest");
      check_input(static_cast<bool>(latest >> name),
                  "parameter 'Checkpoint/restart'",
                  "there is no checkpoint in '" + directory +
                    "' (no file 'latest')",
                  "a directory with a checkpoint, or restart = false");
    }
    checkpoint              = directory + "/" + name;
    const std::string where = "checkpoint '" + checkpoint + "'";
    check_input(is_checkpoint_name(name),
                "file '" + directory + "/latest'",
                "names '" + name + "'",
                "the name of a checkpoint directory, checkpoint_<step>");
    std::ifstream in(checkpoint + "/header");
    check_input(static_cast<bool>(in),
                where,
                "has no readable header",
                "a complete checkpoint written by MeltDEM");
    std::string  magic;
    unsigned int version = 0;
    in >> magic >> version;
    check_input(magic == header_magic,
                where,
                "its header is not a MeltDEM checkpoint header",
                "a checkpoint written by MeltDEM");
    check_input(version == checkpoint_format_version,
                where,
                "format " + std::to_string(version) +
                  ", written by another version of MeltDEM",
                "format " + std::to_string(checkpoint_format_version));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line))
      {
        std::istringstream words(line);
        std::string        key;
        words >> key;
        if (key == "kind" || key == "dim" || key == "ranks")
          {
            std::string v;
            std::getline(words, v);
            values[key] = v.empty() ? v : v.substr(1);
          }
        else if (key == "set")
          {
            std::string k;
            words >> k;
            std::string v;
            std::getline(words, v);
            if (!v.empty() && v[0] == ' ')
              v.erase(0, 1);
            values[k] = v;
          }
        else if (key == "file")
          {
            std::string file, sum;
            FileEntry   entry;
            words >> file >> entry.size >> sum;
            check_input(static_cast<bool>(words) && sum.size() == 16,
                        where,
                        "its header has a damaged line '" + line + "'",
                        "a complete checkpoint written by MeltDEM");
            entry.sum   = std::stoull(sum, nullptr, 16);
            files[file] = entry;
          }
        else if (!key.empty())
          check_input(false,
                      where,
                      "its header has an unknown line '" + line + "'",
                      "a complete checkpoint written by MeltDEM");
      }
    check_input(values.count("kind") && values.count("dim") &&
                  values.count("ranks"),
                where,
                "its header lacks the scene kind, dimension or rank count",
                "a complete checkpoint written by MeltDEM");
    check_input(values["kind"] == kind,
                where,
                "written by a '" + values["kind"] + "' scene",
                "a checkpoint of a '" + kind + "' scene");
    check_input(values["dim"] == std::to_string(dim),
                where,
                "written by a " + values["dim"] + "D run",
                "a checkpoint of a " + std::to_string(dim) + "D scene");
    (void)n_ranks();
  }



  bool
  CheckpointReader::has(const std::string &key) const
  {
    return values.count(key) > 0;
  }



  std::string
  CheckpointReader::get(const std::string &key) const
  {
    const auto it = values.find(key);
    check_input(it != values.end(),
                "checkpoint '" + checkpoint + "'",
                "its header lacks '" + key + "'",
                "a complete checkpoint written by this version of MeltDEM");
    return it->second;
  }



  double
  CheckpointReader::get_double(const std::string &key) const
  {
    const std::string text  = get(key);
    char             *end   = nullptr;
    const double      value = std::strtod(text.c_str(), &end);
    check_input(end != text.c_str() && *end == '\0' && std::isfinite(value),
                "checkpoint '" + checkpoint + "'",
                "'" + key + "' is '" + text + "'",
                "a finite number");
    return value;
  }



  unsigned long
  CheckpointReader::get_unsigned(const std::string &key) const
  {
    const std::string        text  = get(key);
    char                    *end   = nullptr;
    const unsigned long long value = std::strtoull(text.c_str(), &end, 10);
    check_input(end != text.c_str() && *end == '\0' && text[0] != '-',
                "checkpoint '" + checkpoint + "'",
                "'" + key + "' is '" + text + "'",
                "a whole number >= 0");
    return value;
  }



  unsigned int
  CheckpointReader::n_ranks() const
  {
    const std::string text = values.at("ranks");
    char             *end  = nullptr;
    const long        n    = std::strtol(text.c_str(), &end, 10);
    check_input(end != text.c_str() && *end == '\0' && n >= 1 && n < (1 << 24),
                "checkpoint '" + checkpoint + "'",
                "its rank count is '" + text + "'",
                "a whole number >= 1");
    return static_cast<unsigned int>(n);
  }



  bool
  CheckpointReader::has_part(const std::string &name,
                             const unsigned int rank) const
  {
    return files.count(name + "_" + std::to_string(rank)) > 0;
  }



  bool
  CheckpointReader::verify(const std::string &file, const std::string &bytes)
  {
    const auto it = files.find(file);
    if (it == files.end())
      problem = "the header lists no file '" + file + "'";
    else if (bytes.size() != it->second.size)
      problem = "file '" + file + "' has " + std::to_string(bytes.size()) +
                " bytes, the header says " + std::to_string(it->second.size);
    else if (checksum(bytes.data(), bytes.size()) != it->second.sum)
      problem = "file '" + file + "' does not match its checksum (damaged)";
    else
      return true;
    return false;
  }



  std::string
  CheckpointReader::read_part(const std::string &name, const unsigned int rank)
  {
    const std::string file  = name + "_" + std::to_string(rank);
    bool              ok    = false;
    std::string       bytes = read_file(checkpoint + "/" + file, ok);
    if (!ok)
      {
        problem = "file '" + file + "' is missing";
        return "";
      }
    return verify(file, bytes) ? bytes : std::string();
  }



  void
  CheckpointReader::parse_part(
    const std::string                              &name,
    const unsigned int                              rank,
    const std::function<void(const std::string &)> &parse)
  {
    const std::string bytes = read_part(name, rank);
    if (!problem.empty())
      return;
    try
      {
        parse(bytes);
      }
    catch (const std::exception &e)
      {
        problem = name + ", part " + std::to_string(rank) + ": " + e.what();
      }
  }



  std::string
  CheckpointReader::read_shared(const std::string &file)
  {
    bool        ok    = false;
    std::string bytes = read_file(checkpoint + "/" + file, ok);
    if (!ok)
      problem = "file '" + file + "' is missing";
    else if (!verify(file, bytes))
      bytes.clear();
    check_all();
    return bytes;
  }



  void
  CheckpointReader::verify_files(const std::vector<std::string> &names)
  {
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      for (const auto &file : names)
        {
          bool              ok    = false;
          const std::string bytes = read_file(checkpoint + "/" + file, ok);
          if (!ok)
            problem = "file '" + file + "' is missing";
          else
            verify(file, bytes);
          if (!problem.empty())
            break;
        }
    check_all();
  }



  void
  CheckpointReader::check_all()
  {
    for (const std::string &found : Utilities::MPI::all_gather(comm, problem))
      check_input(found.empty(),
                  "checkpoint '" + checkpoint + "'",
                  found,
                  "a complete checkpoint written by MeltDEM (nothing was "
                  "overwritten: restore a copy or restart from an earlier "
                  "one by editing 'latest')");
  }



  namespace
  {
    /// The files of @p directory whose names start with @p prefix (rank 0
    /// lists them, every rank gets the list).
    std::vector<std::string>
    files_with_prefix(const std::string &directory,
                      const std::string &prefix,
                      const MPI_Comm     comm)
    {
      std::vector<std::string> names;
      if (Utilities::MPI::this_mpi_process(comm) == 0)
        {
          for (const auto &entry :
               std::filesystem::directory_iterator(directory))
            {
              const std::string n = entry.path().filename().string();
              if (n.rfind(prefix, 0) == 0)
                names.push_back(n);
            }
          std::sort(names.begin(), names.end());
        }
      return Utilities::MPI::broadcast(comm, names, 0);
    }
  } // namespace



  template <int dim>
  void
  save_mesh(CheckpointWriter                                &writer,
            const parallel::distributed::Triangulation<dim> &mesh)
  {
    mesh.save(writer.path() + "/mesh");
    const MPI_Comm comm = mesh.get_communicator();
    MPI_Barrier(comm);
    writer.add_written_files(files_with_prefix(writer.path(), "mesh", comm));
  }



  template <int dim>
  void
  load_mesh(CheckpointReader                          &reader,
            parallel::distributed::Triangulation<dim> &mesh)
  {
    const auto names =
      files_with_prefix(reader.path(), "mesh", mesh.get_communicator());
    check_input(!names.empty(),
                "checkpoint '" + reader.path() + "'",
                "it holds no mesh",
                "a complete checkpoint written by MeltDEM");
    reader.verify_files(names);
    mesh.load(reader.path() + "/mesh");
  }



  template <int dim>
  void
  rebuild_mesh_storage(
    parallel::distributed::Triangulation<dim> &mesh,
    const std::function<void(parallel::distributed::Triangulation<dim> &)>
                      &create_coarse,
    const std::string &scratch_directory)
  {
    const MPI_Comm    comm = mesh.get_communicator();
    const std::string base = scratch_directory + "/.mesh_rebuild";
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      create_directories(scratch_directory);
    MPI_Barrier(comm);
    mesh.save(base);
    mesh.clear();
    create_coarse(mesh);
    mesh.load(base);
    MPI_Barrier(comm);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      for (const auto &name :
           files_with_prefix(scratch_directory, ".mesh_rebuild", MPI_COMM_SELF))
        std::filesystem::remove(scratch_directory + "/" + name);
  }



  template void
  rebuild_mesh_storage<2>(
    parallel::distributed::Triangulation<2> &,
    const std::function<void(parallel::distributed::Triangulation<2> &)> &,
    const std::string &);
  template void
  rebuild_mesh_storage<3>(
    parallel::distributed::Triangulation<3> &,
    const std::function<void(parallel::distributed::Triangulation<3> &)> &,
    const std::string &);
  template void
  save_mesh<2>(CheckpointWriter &,
               const parallel::distributed::Triangulation<2> &);
  template void
  save_mesh<3>(CheckpointWriter &,
               const parallel::distributed::Triangulation<3> &);
  template void
  load_mesh<2>(CheckpointReader &, parallel::distributed::Triangulation<2> &);
  template void
  load_mesh<3>(CheckpointReader &, parallel::distributed::Triangulation<3> &);
} // namespace MeltDEM
