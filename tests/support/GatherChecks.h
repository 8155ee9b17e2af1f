#pragma once
// What every gather file a run wrote must be, whatever went wrong in the run: the documented
// header (free space's, or with contact's columns), every row complete, no NaN anywhere (inf only
// where documented: cond_lambda at a singular J), and a sidecar FILE.json that a JSON parser reads.
#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "session/Gather.h"

namespace osclab::testing {

/// Empty when `path` (and its sidecar) is well formed; otherwise what is wrong, in one line.
inline std::string gatherProblem(const std::string& path, int dof = 6) {
    std::ifstream in(path);
    if (!in) return path + ": cannot read";
    std::string line;
    std::getline(in, line);
    // Free space's columns, or with a scene or the force task also the contact's.
    const auto joined = [](const std::vector<std::string>& columns) {
        std::string s;
        for (const std::string& c : columns) s += (s.empty() ? "" : ",") + c;
        return s;
    };
    const bool contact = line == joined(gatherColumns(dof, true));
    const std::vector<std::string> columns = gatherColumns(dof, contact);
    if (line != joined(columns)) return path + ": header is '" + line.substr(0, 80) + "'";
    const auto cond = std::find(columns.begin(), columns.end(), "cond_lambda") - columns.begin();
    for (int row = 1; std::getline(in, line); ++row) {
        std::istringstream cells(line);
        std::vector<std::string> v;
        for (std::string cell; std::getline(cells, cell, ',');) v.push_back(cell);
        if (v.size() != columns.size()) {
            return path + ": row " + std::to_string(row) + " has " + std::to_string(v.size()) +
                   " cells, not " + std::to_string(columns.size());
        }
        for (std::size_t i = 0; i < v.size(); ++i) {
            const bool nan = v[i].find("nan") != std::string::npos;
            const bool inf = v[i].find("inf") != std::string::npos;
            if (nan || (inf && static_cast<long>(i) != cond)) {
                return path + ": row " + std::to_string(row) + " column " + columns[i] + " is " +
                       v[i];
            }
        }
    }
    std::ifstream side(path + ".json");
    if (!side) return path + ".json: missing";
    try {
        const nlohmann::json j = nlohmann::json::parse(side);
        if (!j.is_object()) return path + ".json: not an object";
    } catch (const nlohmann::json::exception& e) {
        return path + ".json: " + e.what();
    }
    return {};
}

}  // namespace osclab::testing
