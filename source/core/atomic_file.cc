#include <meltdem/core/atomic_file.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace MeltDEM
{
  void
  write_file_atomically(const std::string                         &path,
                        const std::function<void(std::ostream &)> &writer,
                        const bool                                 binary)
  {
    const std::string temporary = path + ".tmp";
    {
      std::ofstream out(temporary,
                        binary ? std::ios::out | std::ios::binary :
                                 std::ios::out);
      if (!out)
        throw std::runtime_error("cannot open '" + temporary + "' for writing");
      writer(out);
      out.flush();
      if (!out)
        throw std::runtime_error("writing '" + temporary + "' failed");
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rename '" + temporary + "' to '" + path +
                               "': " + std::strerror(errno));
  }



  void
  create_directories(const std::string &directory)
  {
    if (directory.empty())
      return;
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error)
      throw std::runtime_error("cannot create directory '" + directory +
                               "': " + error.message());
  }
} // namespace MeltDEM
