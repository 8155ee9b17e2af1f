#include "study/GatherFile.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace osclab {

namespace {

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    return cells;
}

}  // namespace

GatherFile::GatherFile(const std::string& path) : path_(path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read gather file");
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error(path + ": empty gather file");
    const std::vector<std::string> header = split(line);
    std::vector<std::vector<std::string>> cells(header.size());
    int line_no = 1;
    while (std::getline(in, line)) {
        ++line_no;
        const std::vector<std::string> row = split(line);
        if (row.size() != header.size()) {
            throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " +
                                     std::to_string(row.size()) + " cells, the header has " +
                                     std::to_string(header.size()));
        }
        for (std::size_t c = 0; c < row.size(); ++c) cells[c].push_back(row[c]);
        ++rows_;
    }
    for (std::size_t c = 0; c < header.size(); ++c) {
        std::vector<double> values;
        bool numeric = true;
        for (const std::string& v : cells[c]) {
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            if (v.empty() || end != v.c_str() + v.size()) {
                numeric = false;
                break;
            }
            values.push_back(x);
        }
        if (numeric) {
            numeric_[header[c]] = std::move(values);
        } else {
            text_[header[c]] = cells[c];
        }
    }
}

const std::vector<double>& GatherFile::column(const std::string& name) const {
    const auto it = numeric_.find(name);
    if (it == numeric_.end()) throw std::out_of_range(path_ + ": no numeric column '" + name + "'");
    return it->second;
}

const std::vector<std::string>& GatherFile::text(const std::string& name) const {
    const auto it = text_.find(name);
    if (it == text_.end()) throw std::out_of_range(path_ + ": no text column '" + name + "'");
    return it->second;
}

}  // namespace osclab
