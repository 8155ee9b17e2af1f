// OUT/report.html of `osclab check lab4` (lab4/Check.h): one page, the items with their runs,
// then experiments 1 and 2 from the Lab 4 study on the student's laws beside the study on the
// reference's: their tables cell by cell and their figures side by side.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "io/Files.h"
#include "lab4/Check.h"
#include "sweep/SweepRun.h"

namespace osclab::lab4 {

namespace {

namespace fs = std::filesystem;

std::string html(const std::string& text) {
    std::string out;
    for (const char c : text) {
        if (c == '<')
            out += "&lt;";
        else if (c == '>')
            out += "&gt;";
        else if (c == '&')
            out += "&amp;";
        else if (c == '"')
            out += "&quot;";
        else
            out += c;
    }
    return out;
}

// A study's table (CSV), or none when the study did not write it.
bool readTable(const fs::path& path, sweep::SweepTable& t) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return false;
    try {
        t = sweep::parseTable(io::readWhole(path));
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

// The two studies' table `name` as one: each cell "yours / the reference's", rows by their
// first cell.
std::string sideBySide(const ExperimentRuns& e, const std::string& name) {
    sweep::SweepTable mine, ref;
    if (!readTable(fs::path(e.reference_dir) / name, ref)) return "";
    const bool have = readTable(fs::path(e.student_dir) / name, mine);
    std::ostringstream s;
    s << "<table><tr>";
    for (const std::string& h : ref.header) s << "<th>" << html(h) << "</th>";
    s << "</tr>\n";
    for (const auto& row : ref.rows) {
        const std::vector<std::string>* other = nullptr;
        if (have)
            for (const auto& r : mine.rows)
                if (!r.empty() && r[0] == row[0]) other = &r;
        s << "<tr><td>" << html(row[0]) << "</td>";
        for (std::size_t k = 1; k < row.size(); ++k) {
            const std::string yours = other && k < other->size() ? (*other)[k] : "-";
            s << "<td><b>" << html(yours) << "</b> / " << html(row[k]) << "</td>";
        }
        s << "</tr>\n";
    }
    s << "</table>\n";
    return s.str();
}

std::string figures(const ExperimentRuns& e, const fs::path& report_dir) {
    std::ostringstream s;
    const fs::path plots = fs::path(e.reference_dir) / "plots";
    std::error_code ec;
    if (!fs::is_directory(plots, ec)) return "";
    std::vector<std::string> pngs;
    for (const fs::directory_entry& f : fs::directory_iterator(plots))
        if (f.path().extension() == ".png") pngs.push_back(f.path().filename().string());
    std::sort(pngs.begin(), pngs.end());
    for (const std::string& png : pngs) {
        const fs::path mine = fs::path(e.student_dir) / "plots" / png;
        s << "<h3>" << html(png) << "</h3><div class=pair>";
        if (fs::exists(mine, ec))
            s << "<figure><img src=\"" << html(fs::relative(mine, report_dir).string())
              << "\"><figcaption>your laws</figcaption></figure>";
        else
            s << "<figure><figcaption>your laws: no figure</figcaption></figure>";
        s << "<figure><img src=\"" << html(fs::relative(plots / png, report_dir).string())
          << "\"><figcaption>the reference's</figcaption></figure></div>\n";
    }
    return s.str();
}

}  // namespace

void writeCheckReport(const CheckOptions& o, const CheckResult& c, const std::string& path) {
    const fs::path dir = fs::path(path).parent_path();
    std::ostringstream s;
    s << "<!doctype html><html><head><meta charset=utf-8><title>Lab 4 check</title><style>"
         "body{font-family:sans-serif;max-width:1200px;margin:2em auto}table{border-collapse:"
         "collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 6px;font-size:90%}"
         ".pass{color:#070}.fail{color:#b00;font-weight:bold}.runs{font-size:85%;color:#444}"
         ".pair{display:flex;gap:1em}figure{margin:0;flex:1}img{width:100%}</style></head><body>\n";
    long passed = 0;
    for (const ItemResult& r : c.items) passed += r.passed;
    s << "<h1>Lab 4 check: " << passed << " of " << c.items.size() << " items pass</h1>\n";
    s << "<p>" << html(c.kit) << ", seed " << o.seed << ", " << o.pairs
      << " random pose pairs per motion item" << (o.hidden.empty() ? "" : ", hidden pairs")
      << "; children: " << html(c.confinement)
      << ". Every value is measured on the plant, the reference laws beside yours on the same "
         "plant (docs/teaching.md).</p>\n";
    s << "<table><tr><th>item</th><th>the handout's requirement</th><th>measured</th>"
         "<th>tolerance</th><th>result</th><th>what was measured</th></tr>\n";
    for (const ItemResult& r : c.items) {
        std::ostringstream m, t;
        m.precision(3);
        t.precision(3);
        if (std::isfinite(r.measured))
            m << r.measured << " " << r.unit;
        else
            m << "-";
        t << r.tolerance << " " << r.unit;
        s << "<tr><td>" << html(r.item) << "</td><td>" << html(r.requirement) << "</td><td>"
          << html(m.str()) << "</td><td>" << html(t.str())
          << "</td><td class=" << (r.passed ? "pass>pass" : "fail>FAIL") << "</td><td>"
          << html(r.detail);
        if (!r.lines.empty()) {
            s << "<div class=runs>";
            for (const std::string& l : r.lines) s << html(l) << "<br>";
            s << "</div>";
        }
        s << "</td></tr>\n";
    }
    s << "</table>\n";
    if (c.experiments.ran) {
        const ExperimentRuns& e = c.experiments;
        s << "<h2>Experiments 1 and 2, from your controllers</h2>\n<p>The Lab 4 study run on "
             "your laws (<a href=\""
          << html(fs::relative(fs::path(e.student_dir) / "report.html", dir).string())
          << "\">its report</a>) and on the reference's (<a href=\""
          << html(fs::relative(fs::path(e.reference_dir) / "report.html", dir).string())
          << "\">its report</a>): reported, not graded. Each cell is <b>yours</b> / the "
             "reference's. xtrack is osclab's (the kit has none).";
        if (!e.error.empty()) s << " <span class=fail>" << html(e.error) << "</span>";
        s << "</p>\n<h3>Experiment 1</h3>\n"
          << sideBySide(e, "exp1_motion.csv") << sideBySide(e, "exp1_tracking.csv")
          << "<h3>Experiment 2</h3>\n"
          << sideBySide(e, "exp2_table.csv") << "<h2>Figures</h2>\n"
          << figures(e, dir);
    }
    s << "</body></html>\n";
    io::writeWhole(path, s.str());
}

}  // namespace osclab::lab4
