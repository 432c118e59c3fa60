// MATLAB .mat files (level 5, as the NYU dataset ships them) through matio: numeric arrays read into
// doubles with their dimensions, cell arrays of strings, and writing both. Column-major, as MATLAB:
// element (i0, i1, ..., ik) of dims (d0, d1, ..., dk) is data[i0 + d0 (i1 + d1 (i2 + ...))].
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace handpose {

struct MatArray {
  std::vector<std::size_t> dims;
  std::vector<double> data;  // column-major

  std::size_t Count() const;
  // Column-major index of a full subscript.
  std::size_t Index(const std::vector<std::size_t>& subscript) const;
};

// Names of the variables in a .mat file. Throws Error naming the file if it is not a readable .mat.
std::vector<std::string> ListMatVariables(const std::filesystem::path& path);

// Reads a real numeric variable (any MATLAB numeric class, converted to double).
MatArray ReadMatArray(const std::filesystem::path& path, const std::string& name);

// Reads a cell array of character strings (e.g. NYU's joint_names).
std::vector<std::string> ReadMatStrings(const std::filesystem::path& path, const std::string& name);

struct MatVariable {
  std::string name;
  MatArray array;                     // used when strings is empty
  std::vector<std::string> strings;   // a 1 x N cell array of strings when non-empty
};

// Writes the variables to a level-5 .mat file (zlib-compressed), atomically.
void WriteMatFile(const std::filesystem::path& path, const std::vector<MatVariable>& variables);

}  // namespace handpose
