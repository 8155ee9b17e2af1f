#include "study/Report.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/Files.h"

namespace osclab::report {

namespace fs = std::filesystem;

std::string fmt(double v, const char* format) {
    if (std::isnan(v)) return "not reached";
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

std::string pct(double v) { return fmt(100.0 * v, "%.1f%%"); }

std::string gnuplotString(std::string_view text) {
    // Double quotes, for the newline's escape; inside them gnuplot expands `command` and
    // backslash escapes, so backquotes, backslashes and quotes are escaped too.
    std::string s = "\"";
    for (const char c : text) {
        if (c == '\\' || c == '"' || c == '`') {
            s += '\\';
            s += c;
        } else if (c == '\n') {
            s += "\\n";
        } else if (c == '\r') {
            s += "\\r";
        } else {
            s += c;
        }
    }
    return s + "\"";
}

std::string gnuplotFile(const fs::path& path) {
    return gnuplotString(fs::absolute(path).lexically_normal().string());
}

namespace {

// gnuplot on `script`, what it prints into `log`: a program and its arguments, no shell in
// between. Its exit code, or -1 when it could not start or did not exit.
int runGnuplot(const fs::path& script, const fs::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    const std::string program = "gnuplot", file = fs::absolute(script).string();
    char* argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(file.c_str()), nullptr};
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) return -1;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

void Plotter::plot(const std::string& name, const std::string& body, int width, int height) {
    const std::string size = " size " + std::to_string(width) + "," + std::to_string(height);
    for (const char* kind : {"png", "svg"}) {
        const fs::path out = dir_ / (name + "." + kind);
        const fs::path gp = dir_ / (name + "." + kind + ".gp");
        writeFile(gp, (std::string(kind) == "png"
                           ? "set terminal pngcairo" + size + " enhanced font 'DejaVu Sans,11'\n"
                           : "set terminal svg" + size +
                                 " enhanced font 'DejaVu Sans,11' background '#ffffff'\n") +
                          "set output " + gnuplotFile(out) + "\n" + "set encoding utf8\n" +
                          "set datafile separator ','\nset grid\nset key outside below center "
                          "horizontal\n" +
                          body + "\nunset output\n");
        // gnuplot's own output (warnings such as an empty range) goes to a log, shown only
        // when it fails.
        const fs::path log = dir_ / (name + "." + kind + ".log");
        if (runGnuplot(gp, log) != 0 || !fs::exists(out) || fs::file_size(out) == 0) {
            std::string said = readFile(log);
            if (said.size() > 400) said = "..." + said.substr(said.size() - 400);
            throw std::runtime_error("gnuplot failed on " + gp.string() + ": " + said);
        }
        fs::remove(gp);
        fs::remove(log);
        written_.push_back(out.string());
    }
}

namespace {
// A field as RFC 4180 writes it: in quotes (a quote doubled) when it holds a comma, a quote or a
// line break ("joint path, integral of |dq/dt| (rad)"), as it is otherwise.
std::string csvField(const std::string& f) {
    if (f.find_first_of(",\"\n\r") == std::string::npos) return f;
    std::string q = "\"";
    for (const char c : f) {
        if (c == '"') q += '"';
        q += c;
    }
    return q + '"';
}
}  // namespace

std::string Table::csv() const {
    std::string s;
    for (std::size_t i = 0; i < header.size(); ++i) s += (i ? "," : "") + csvField(header[i]);
    s += "\n";
    for (const auto& r : rows) {
        for (std::size_t i = 0; i < r.size(); ++i) s += (i ? "," : "") + csvField(r[i]);
        s += "\n";
    }
    return s;
}

std::string Table::markdown() const {
    std::string s = "|";
    for (const auto& h : header) s += " " + h + " |";
    s += "\n|";
    for (std::size_t i = 0; i < header.size(); ++i) s += "---|";
    s += "\n";
    for (const auto& r : rows) {
        s += "|";
        for (const auto& c : r) s += " " + c + " |";
        s += "\n";
    }
    return s;
}

std::string Table::html() const {
    std::string s = "<table><tr>";
    for (const auto& h : header) s += "<th>" + h + "</th>";
    s += "</tr>";
    for (const auto& r : rows) {
        s += "<tr>";
        for (const auto& c : r) s += "<td>" + c + "</td>";
        s += "</tr>";
    }
    return s + "</table>";
}

void writeFile(const fs::path& path, const std::string& text) { io::writeWhole(path, text); }

std::string readFile(const fs::path& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

Report::Report(std::string title) {
    md_ = "# " + title + "\n\n";
    html_ =
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>" + title +
        "</title><style>body{font-family:sans-serif;max-width:1000px;margin:auto}table{border-"
        "collapse:collapse;font-size:12px}td,th{border:1px solid #999;padding:3px}svg{max-width:"
        "100%;height:auto}</style></head><body><h1>" +
        title + "</h1>";
}

std::string inlineHtml(const std::string& md) {
    std::string out;
    bool code = false, bold = false, em = false;
    for (std::size_t i = 0; i < md.size(); ++i) {
        const char c = md[i];
        if (c == '`') {
            out += code ? "</code>" : "<code>";
            code = !code;
        } else if (code) {
            out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
        } else if (c == '*' && i + 1 < md.size() && md[i + 1] == '*') {
            out += bold ? "</b>" : "<b>";
            bold = !bold;
            ++i;
        } else if (c == '*') {
            out += em ? "</i>" : "<i>";
            em = !em;
        } else if (c == '<') {
            out += "&lt;";
        } else if (c == '>') {
            out += "&gt;";
        } else if (c == '&') {
            out += "&amp;";
        } else {
            out += c;
        }
    }
    return out;
}

void Report::heading(const std::string& text) {
    md_ += "## " + text + "\n\n";
    html_ += "<h2>" + inlineHtml(text) + "</h2>";
}

void Report::paragraph(const std::string& text) {
    md_ += text + "\n\n";
    html_ += "<p>" + inlineHtml(text) + "</p>";
}

void Report::figures(const fs::path& plots_dir, const std::string& relative_dir,
                     std::initializer_list<std::string> names) {
    for (const std::string& n : names) {
        if (fs::exists(plots_dir / (n + ".png")))
            md_ += "![" + n + "](" + relative_dir + "/" + n + ".png)\n\n";
        const fs::path svg = plots_dir / (n + ".svg");
        if (fs::exists(svg)) {
            const std::string s = readFile(svg);
            const auto at = s.find("<svg");
            html_ += "<figure>" + (at == std::string::npos ? s : s.substr(at)) + "</figure>";
        }
    }
}

void Report::table(const Table& t) {
    md_ += t.markdown() + "\n";
    html_ += t.html();
}

void Report::view(const view::View& v) {
    if (v.runs.empty()) return;
    md_ += "*3-D view: " + v.title + " (animated, in report.html).*\n\n";
    html_ += view::viewHtml(v);
    has_views_ = true;
}

void Report::write(const fs::path& dir) const {
    writeFile(dir / "report.md", md_);
    writeFile(dir / "report.html",
              html_ + (has_views_ ? view::viewerScripts() : std::string()) + "</body></html>\n");
}

}  // namespace osclab::report
