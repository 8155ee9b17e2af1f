#pragma once
// Reading a gather file (the shell's CSV, docs/shell.md) back for analysis.

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace osclab {

/// The numeric columns of a gather CSV, by header name (text columns such as `mode` are kept
/// as strings).
class GatherFile {
  public:
    /// Throws std::runtime_error naming the file and line when it cannot be read or a row has
    /// the wrong number of cells.
    explicit GatherFile(const std::string& path);

    std::size_t rows() const { return rows_; }
    /// Column by name; throws std::out_of_range naming it when absent.
    const std::vector<double>& column(const std::string& name) const;
    const std::vector<std::string>& text(const std::string& name) const;
    const std::string& path() const { return path_; }

  private:
    std::string path_;
    std::size_t rows_ = 0;
    std::map<std::string, std::vector<double>> numeric_;
    std::map<std::string, std::vector<std::string>> text_;
};

}  // namespace osclab
