#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

namespace MeltDEM
{
  std::string
  input_error_message(const std::string &where,
                      const std::string &problem,
                      const std::string &allowed)
  {
    std::string message = where + ": " + problem;
    if (!allowed.empty())
      message += ". Allowed: " + allowed;
    return message;
  }



  std::string
  to_string(const double value)
  {
    std::ostringstream s;
    s << std::setprecision(6) << value;
    return s.str();
  }



  void
  parse_parameter_file(ParameterHandler  &prm,
                       const std::string &filename,
                       const bool         skip_undefined)
  {
    {
      std::ifstream probe(filename);
      check_input(static_cast<bool>(probe),
                  "parameter file '" + filename + "'",
                  "cannot be opened for reading",
                  "the path of an existing, readable .prm file");
    }
    check_include_cycles(filename);
    try
      {
        prm.parse_input(filename, "", skip_undefined);
      }
    catch (const ExceptionBase &e)
      {
        std::ostringstream info;
        e.print_info(info);
        std::string text = info.str();
        while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
          text.pop_back();
        text.erase(0, text.find_first_not_of(" \n"));
        throw InputError(
          text +
          "\n  (`meltdem --print-parameters` lists every parameter with its "
          "allowed values)");
      }
  }



  namespace
  {
    /// The files named by "include FILE" lines of @p filename, with their
    /// line numbers, as deal.II's ParameterHandler reads them (a comment
    /// after '#' removed, the keyword at the start of the line, the path
    /// as written, relative to the working directory).
    std::vector<std::pair<unsigned int, std::string>>
    included_files(const std::string &filename)
    {
      std::vector<std::pair<unsigned int, std::string>> found;
      std::ifstream                                     in(filename);
      std::string                                       line;
      for (unsigned int n = 1; std::getline(in, line); ++n)
        {
          line = line.substr(0, line.find('#'));
          line.erase(0, line.find_first_not_of(" \t"));
          if (line.rfind("include ", 0) != 0 && line.rfind("INCLUDE ", 0) != 0)
            continue;
          std::string path = line.substr(8);
          path.erase(0, path.find_first_not_of(" \t"));
          path.erase(path.find_last_not_of(" \t\r") + 1);
          if (!path.empty())
            found.emplace_back(n, path);
        }
      return found;
    }

    std::string
    identity(const std::string &path)
    {
      std::error_code ec;
      const auto      p = std::filesystem::weakly_canonical(path, ec);
      return ec ? path : p.string();
    }

    void
    follow_includes(const std::string        &filename,
                    std::vector<std::string> &chain,
                    std::vector<std::string> &names)
    {
      for (const auto &[line, path] : included_files(filename))
        {
          const std::string id = identity(path);
          const auto        at = std::find(chain.begin(), chain.end(), id);
          if (at != chain.end())
            {
              std::string cycle;
              for (auto k = static_cast<std::size_t>(at - chain.begin());
                   k < names.size();
                   ++k)
                cycle += names[k] + " -> ";
              throw InputError(input_error_message(
                "parameter file '" + filename + "', line " +
                  std::to_string(line),
                "'include " + path + "' closes a cycle of includes (" + cycle +
                  path + ")",
                "includes that end: a file may not include itself, directly "
                "or through others"));
            }
          check_input(chain.size() < 64,
                      "parameter file '" + filename + "', line " +
                        std::to_string(line),
                      "includes nested more than 64 deep",
                      "at most 64 levels of include");
          std::ifstream probe(path);
          if (!probe)
            continue; // ParameterHandler names the file it cannot open
          chain.push_back(id);
          names.push_back(path);
          follow_includes(path, chain, names);
          chain.pop_back();
          names.pop_back();
        }
    }
  } // namespace



  namespace
  {
    void
    collect_subsections(const std::string        &filename,
                        std::vector<std::string> &stack,
                        std::set<std::string>    &found,
                        const unsigned int        depth)
    {
      std::ifstream in(filename);
      std::string   line;
      while (std::getline(in, line))
        {
          line = line.substr(0, line.find('#'));
          line.erase(0, line.find_first_not_of(" \t"));
          line.erase(line.find_last_not_of(" \t\r") + 1);
          const auto keyword = [&](const std::string &word) {
            std::string upper = word;
            for (char &c : upper)
              c = static_cast<char>(std::toupper(c));
            return line.size() > word.size() &&
                   (line.rfind(word, 0) == 0 || line.rfind(upper, 0) == 0) &&
                   (line[word.size()] == ' ' || line[word.size()] == '\t');
          };
          if (keyword("subsection"))
            {
              std::string name = line.substr(11);
              name.erase(0, name.find_first_not_of(" \t"));
              stack.push_back(name);
              std::string path;
              for (const auto &s : stack)
                path += (path.empty() ? "" : "/") + s;
              found.insert(path);
            }
          else if ((line == "end" || line == "END") && !stack.empty())
            stack.pop_back();
          else if (keyword("include") && depth < 64)
            {
              std::string path = line.substr(8);
              path.erase(0, path.find_first_not_of(" \t"));
              collect_subsections(path, stack, found, depth + 1);
            }
        }
    }
  } // namespace



  std::set<std::string>
  subsections_in_file(const std::string &filename)
  {
    std::vector<std::string> stack;
    std::set<std::string>    found;
    collect_subsections(filename, stack, found, 0);
    return found;
  }



  void
  check_include_cycles(const std::string &filename)
  {
    std::vector<std::string> chain = {identity(filename)}, names = {filename};
    follow_includes(filename, chain, names);
  }



  std::string
  resolve_input_path(const std::string &path, const std::string &parameter_file)
  {
    if (path.empty() || path[0] == '/')
      return path;
    const auto slash = parameter_file.find_last_of('/');
    if (slash == std::string::npos)
      return path;
    return parameter_file.substr(0, slash + 1) + path;
  }



  namespace
  {
    /// Write @p text as comment lines of at most @p width characters.
    void
    print_comment(std::ostream      &out,
                  const std::string &indent,
                  const std::string &text,
                  const std::size_t  width = 78)
    {
      std::istringstream words(text);
      std::string        word, line;
      while (words >> word)
        {
          if (!line.empty() &&
              indent.size() + 2 + line.size() + 1 + word.size() > width)
            {
              out << indent << "# " << line << '\n';
              line.clear();
            }
          line += (line.empty() ? "" : " ") + word;
        }
      if (!line.empty())
        out << indent << "# " << line << '\n';
    }

    void
    print_tree(std::ostream                      &out,
               const boost::property_tree::ptree &tree,
               const std::string                 &indent)
    {
      // entries first, then subsections, as deal.II's PRM style does
      std::size_t width = 0;
      for (const auto &[name, node] : tree)
        if (node.count("value"))
          width = std::max(width, name.size());
      for (const auto &[name, node] : tree)
        if (node.count("value"))
          {
            out << '\n';
            print_comment(out,
                          indent,
                          node.get<std::string>("documentation", ""));
            print_comment(out,
                          indent,
                          "allowed: " +
                            node.get<std::string>("pattern_description", ""));
            const std::string value = node.get<std::string>("value"),
                              def = node.get<std::string>("default_value", "");
            out << indent << "set " << name
                << std::string(width - name.size(), ' ') << " = " << value;
            if (value != def)
              out << "  # default: " << def;
            out << '\n';
          }
      for (const auto &[name, node] : tree)
        if (!node.count("value"))
          {
            out << '\n' << indent << "subsection " << name << '\n';
            print_tree(out, node, indent + "  ");
            out << indent << "end\n";
          }
    }
  } // namespace



  void
  print_documented_parameters(const ParameterHandler &prm, std::ostream &out)
  {
    std::stringstream json;
    prm.print_parameters(json, ParameterHandler::OutputStyle::JSON);
    boost::property_tree::ptree tree;
    boost::property_tree::read_json(json, tree);
    out
      << "# MeltDEM parameters: every entry with its documentation, allowed values\n"
         "# and value. The lists of materials, pairs and walls are sized by\n"
         "# 'Materials/number of materials' and 'Walls/number of walls'.\n";
    print_tree(out, tree, "");
  }



  Patterns::List
  vector_pattern()
  {
    return Patterns::List(Patterns::Double(), 1, 3, ",");
  }



  std::vector<std::string>
  split_list(const std::string &text, const char separator)
  {
    std::vector<std::string> entries;
    if (text.find_first_not_of(" \t") == std::string::npos)
      return entries;
    std::stringstream stream(text);
    std::string       entry;
    while (std::getline(stream, entry, separator))
      {
        const auto begin = entry.find_first_not_of(" \t\r");
        const auto end   = entry.find_last_not_of(" \t\r");
        entries.push_back(begin == std::string::npos ?
                            std::string() :
                            entry.substr(begin, end - begin + 1));
      }
    return entries;
  }



  double
  to_number(const std::string &entry)
  {
    std::size_t end   = 0;
    double      value = 0;
    try
      {
        value = std::stod(entry, &end);
      }
    catch (...)
      {
        end = 0;
      }
    // std::stod also reads hexadecimal ("0x10" = 16), "inf" and "nan":
    // decimal only
    const bool decimal =
      entry.find_first_not_of("0123456789+-.eE") == std::string::npos;
    return decimal && end == entry.size() && !entry.empty() ?
             value :
             std::numeric_limits<double>::quiet_NaN();
  }



  namespace
  {
    std::vector<double>
    parse_numbers(const std::string &text, const std::string &parameter)
    {
      std::vector<double> values;
      for (const auto &entry : split_list(text))
        {
          const double value = to_number(entry);
          check_input(std::isfinite(value),
                      "parameter '" + parameter + "'",
                      "'" + entry + "' in '" + text + "' is not a number",
                      "a comma separated list of numbers");
          values.push_back(value);
        }
      return values;
    }
  } // namespace



  template <int dim>
  Tensor<1, dim>
  parse_vector(const std::string &text, const std::string &parameter)
  {
    const std::vector<double> values = parse_numbers(text, parameter);
    const bool ok = (values.size() == static_cast<std::size_t>(dim)) ||
                    (dim == 2 && values.size() == 3 && values[2] == 0.);
    check_input(ok,
                "parameter '" + parameter + "'",
                "'" + text + "' has " + std::to_string(values.size()) +
                  " components in a " + std::to_string(dim) +
                  "-dimensional scene",
                dim == 3 ? "three values" :
                           "two values, or three with a zero third value");
    Tensor<1, dim> result;
    for (int d = 0; d < dim; ++d)
      result[d] = values[d];
    return result;
  }



  template <int dim>
  Point<dim>
  parse_point(const std::string &text, const std::string &parameter)
  {
    std::string in = text;
    if (const auto parts = split_list(text); dim == 2 && parts.size() == 3)
      in = parts[0] + ", " + parts[1];
    return Point<dim>(parse_vector<dim>(in, parameter));
  }



  template <int dim>
  std::set<types::boundary_id>
  parse_box_faces(const std::string &text, const std::string &parameter)
  {
    std::set<types::boundary_id> ids;
    for (const auto &item : Utilities::split_string_list(text, ','))
      {
        int id = -1;
        try
          {
            id = Utilities::string_to_int(item);
          }
        catch (...)
          {
          }
        check_input(id >= 0 && id < 2 * dim,
                    "parameter '" + parameter + "'",
                    "'" + item + "'",
                    "box face ids 0 ... " + std::to_string(2 * dim - 1));
        check_input(ids.insert(id).second,
                    "parameter '" + parameter + "'",
                    "face " + item + " named twice",
                    "each face once");
      }
    return ids;
  }



  template <int dim>
  std::vector<unsigned int>
  parse_subdivisions(const std::string &text, const std::string &parameter)
  {
    std::string in = text;
    if (const auto parts = split_list(text);
        dim == 2 && parts.size() == 3 && parts[2] == "1")
      in = parts[0] + ", " + parts[1];
    const Tensor<1, dim>      n = parse_vector<dim>(in, parameter);
    std::vector<unsigned int> cells(dim);
    double                    product = 1;
    for (int d = 0; d < dim; ++d)
      {
        check_input(n[d] >= 1 && n[d] == std::round(n[d]) && n[d] < 1e4,
                    "parameter '" + parameter + "'",
                    to_string(n[d]),
                    "whole numbers >= 1, below 1e4");
        cells[d] = static_cast<unsigned int>(n[d]);
        product *= n[d];
      }
    // every rank holds the whole coarse mesh (p4est)
    check_input(product <= max_coarse_cells,
                "parameter '" + parameter + "'",
                to_string(product) + " coarse cells",
                "at most " + to_string(max_coarse_cells) +
                  " (the coarse mesh is stored on every rank): fewer "
                  "subdivisions and more refinements");
    return cells;
  }



  template <int dim>
  AngularVector<dim>
  parse_axial_vector(const std::string &text, const std::string &parameter)
  {
    const std::vector<double> values = parse_numbers(text, parameter);
    AngularVector<dim>        result;
    if constexpr (dim == 2)
      {
        const bool ok =
          values.size() == 1 ||
          (values.size() == 3 && values[0] == 0. && values[1] == 0.);
        check_input(ok,
                    "parameter '" + parameter + "'",
                    "'" + text +
                      "' is not an out-of-plane rotation of a 2D scene",
                    "one value (the z component), or three values with "
                    "zero x and y components");
        result[0] = values.back();
      }
    else
      {
        check_input(values.size() == 3,
                    "parameter '" + parameter + "'",
                    "'" + text + "' has " + std::to_string(values.size()) +
                      " components in a 3-dimensional scene",
                    "three values");
        for (int d = 0; d < 3; ++d)
          result[d] = values[d];
      }
    return result;
  }



  template Tensor<1, 2>
  parse_vector<2>(const std::string &, const std::string &);
  template Tensor<1, 3>
  parse_vector<3>(const std::string &, const std::string &);
  template Point<2>
  parse_point<2>(const std::string &, const std::string &);
  template Point<3>
  parse_point<3>(const std::string &, const std::string &);
  template std::vector<unsigned int>
  parse_subdivisions<2>(const std::string &, const std::string &);
  template std::vector<unsigned int>
  parse_subdivisions<3>(const std::string &, const std::string &);
  template std::set<types::boundary_id>
  parse_box_faces<2>(const std::string &, const std::string &);
  template std::set<types::boundary_id>
  parse_box_faces<3>(const std::string &, const std::string &);
  template AngularVector<2>
  parse_axial_vector<2>(const std::string &, const std::string &);
  template AngularVector<3>
  parse_axial_vector<3>(const std::string &, const std::string &);
} // namespace MeltDEM
