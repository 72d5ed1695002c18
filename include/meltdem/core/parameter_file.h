#ifndef meltdem_core_parameter_file_h
#define meltdem_core_parameter_file_h

#include <meltdem/core/tensor_utilities.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/types.h>

#include <set>
#include <string>
#include <vector>

namespace MeltDEM
{
  /**
   * Read @p filename into @p prm. deal.II's parse errors (unknown entry or
   * subsection, value not matching its pattern, unbalanced subsections) come
   * back as InputError whose message names the file, the line and what is
   * allowed. With @p skip_undefined, entries not declared in @p prm are
   * ignored (used for the first of the two passes that size the lists of
   * materials and walls).
   */
  /**
   * Refuse (InputError naming the file and line) a parameter file whose
   * "include" lines form a cycle or nest deeper than 64 levels; deal.II's
   * parser would recurse without end. Called by parse_parameter_file().
   */
  void
  check_include_cycles(const std::string &filename);

  /// The subsections that "subsection NAME" lines of @p filename (and of
  /// the files it includes) open, as paths "Walls/wall 0".
  std::set<std::string>
  subsections_in_file(const std::string &filename);

  void
  parse_parameter_file(ParameterHandler  &prm,
                       const std::string &filename,
                       const bool         skip_undefined = false);

  /**
   * Print every parameter of @p prm as a valid parameter file: for each
   * entry its documentation, its allowed values (the pattern) and its value,
   * with the default beside it where they differ.
   */
  void
  print_documented_parameters(const ParameterHandler &prm, std::ostream &out);

  /// Pattern of a vector parameter: a comma separated list of 1 to 3 numbers.
  Patterns::List
  vector_pattern();

  /**
   * Read a vector parameter (see vector_pattern()). In 3D exactly three
   * values are required; in 2D two values, or three with a zero third value
   * (so that the 3D defaults "0, 0, 0" serve both).
   *
   * @param parameter  full path of the parameter, for the error message.
   */
  template <int dim>
  Tensor<1, dim>
  parse_vector(const std::string &text, const std::string &parameter);

  /**
   * Read a point parameter: as parse_vector(), except that a 2D scene
   * ignores a third coordinate (so that 3D default points serve 2D scenes).
   */
  template <int dim>
  Point<dim>
  parse_point(const std::string &text, const std::string &parameter);

  /// The most cells a coarse box mesh may have (parse_subdivisions()).
  constexpr double max_coarse_cells = 1e6;

  /**
   * Read the cells per direction of a box: whole numbers >= 1 (below 1e4),
   * at most max_coarse_cells in all; a 2D scene accepts a third value 1 (the
   * 3D default "1, 1, 1").
   */
  template <int dim>
  std::vector<unsigned int>
  parse_subdivisions(const std::string &text, const std::string &parameter);

  /**
   * Read a list of faces of a box mesh made with colorize = true: distinct
   * face ids 0 ... 2 dim - 1, comma-separated (empty: none).
   */
  template <int dim>
  std::set<types::boundary_id>
  parse_box_faces(const std::string &text, const std::string &parameter);

  /**
   * Read an axial vector parameter (angular velocity): three values in 3D;
   * in 2D the single out-of-plane value, or three values of which only the
   * third may be nonzero.
   */
  template <int dim>
  AngularVector<dim>
  parse_axial_vector(const std::string &text, const std::string &parameter);

  /// @p path as given if absolute or empty, else relative to the directory
  /// of @p parameter_file (input files named in a parameter file are found
  /// beside it, wherever the run starts).
  std::string
  resolve_input_path(const std::string &path,
                     const std::string &parameter_file);

  /// The decimal number @p entry spells in full (std::stod accepting all of
  /// it), or NaN for an empty entry, trailing characters, hexadecimal, "inf",
  /// "nan" or no number at all.
  double
  to_number(const std::string &entry);

  /// Split a comma separated list into trimmed entries (empty list for an
  /// empty or blank string).
  std::vector<std::string>
  split_list(const std::string &text, const char separator = ',');
} // namespace MeltDEM

#endif
