#pragma once
// What every study writes: gnuplot figures (PNG and SVG from one script), tables (CSV, Markdown,
// HTML), and a report as Markdown plus one self-contained HTML page with the SVGs and the 3-D
// views inline.

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "view/ViewerPage.h"

namespace osclab::report {

/// A number for a table or a sentence ("not reached" for NaN).
std::string fmt(double v, const char* format = "%.4g");
/// 100·v with one decimal and a percent sign.
std::string pct(double v);

/// `text` as a gnuplot string that gnuplot reads back as the same text: double-quoted, with
/// backslash, quote and backquote (gnuplot's command substitution) escaped and a line break as
/// \n, so that no text of a user's ends the string or the command. Tested by gnuplot printing
/// it back (tests/apps/test_NoShell.cpp). For titles, labels and file names.
std::string gnuplotString(std::string_view text);
/// A file's path for a gnuplot script: absolute (so that it never starts with '<' or '|', which
/// gnuplot reads as a pipe from or to a command), as a gnuplotString.
std::string gnuplotFile(const std::filesystem::path& path);

/// Runs gnuplot on NAME.gp bodies, writing DIR/NAME.png and DIR/NAME.svg. The body holds the
/// axes, labels (with units) and plot commands; the terminal, output and grid come from here.
class Plotter {
  public:
    explicit Plotter(std::filesystem::path dir) : dir_(std::move(dir)) {}
    /// Throws std::runtime_error when gnuplot fails or writes nothing.
    void plot(const std::string& name, const std::string& body, int width = 900, int height = 600);
    const std::vector<std::string>& written() const { return written_; }
    const std::filesystem::path& dir() const { return dir_; }

  private:
    std::filesystem::path dir_;
    std::vector<std::string> written_;
};

struct Table {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    std::string csv() const;
    std::string markdown() const;
    std::string html() const;
};

/// The HTML of one line of the reports' Markdown: `code`, **bold** and *italics*; <, > and &
/// escaped.
std::string inlineHtml(const std::string& markdown);

/// Writes `text` to `path` whole (io::writeWhole: written beside it, then renamed). Throws
/// io::FileError naming the file and the OS error.
void writeFile(const std::filesystem::path& path, const std::string& text);
std::string readFile(const std::filesystem::path& path);

/// A report built section by section, as Markdown and as one self-contained HTML page.
class Report {
  public:
    explicit Report(std::string title);
    void heading(const std::string& text);
    void paragraph(const std::string& text);
    /// Markdown links the PNG (relative to the report), HTML inlines the SVG; skipped when the
    /// figure was not drawn.
    void figures(const std::filesystem::path& plots_dir, const std::string& relative_dir,
                 std::initializer_list<std::string> names);
    void table(const Table& t);
    /// An animated 3-D view of runs: the viewer in the HTML (its scripts once, at the end of the
    /// page), a line pointing to it in the Markdown. Skipped for a view without runs.
    void view(const view::View& v);
    /// Writes DIR/report.md and DIR/report.html. Throws view::ViewError when the report has
    /// views and three.js cannot be read.
    void write(const std::filesystem::path& dir) const;

  private:
    std::string md_, html_;
    bool has_views_ = false;
};

}  // namespace osclab::report
