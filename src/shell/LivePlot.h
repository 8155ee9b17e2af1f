#pragma once
// A live plot of gather columns while a run goes on (the kit's startplot / stopplot / plotrate):
// a gnuplot window on the X display, fed the rows through a socket and redrawn at most `rate`
// times per second of wall time. Nothing the user typed reaches gnuplot but column names the
// gather file has (checked by the shell) and numbers.

#include <sys/types.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

namespace osclab {

/// The plot cannot be shown here: what() says why in one line (no display, no gnuplot with an
/// X11 terminal, gnuplot would not start).
class LivePlotUnavailable : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

class LivePlot {
  public:
    /// A window plotting `columns` (their values come with add()) against t. Throws
    /// LivePlotUnavailable when DISPLAY is not set, gnuplot has no X11 terminal, or it cannot be
    /// started.
    LivePlot(std::vector<std::string> columns, double rate_hz);
    /// Closes the window: gnuplot is told to quit and waited for (killed after 2 s).
    ~LivePlot();
    LivePlot(const LivePlot&) = delete;
    LivePlot& operator=(const LivePlot&) = delete;

    /// One sample: t (s) and the columns' values, in the constructor's order. Redraws when
    /// 1/rate s of wall time have passed since the last drawing.
    void add(double t, const std::vector<double>& values);
    /// Redraws now (the end of a command).
    void redraw();
    void setRate(double hz) { rate_ = hz; }
    const std::vector<std::string>& columns() const { return columns_; }
    pid_t pid() const { return pid_; }     ///< gnuplot's process
    long drawn() const { return drawn_; }  ///< redraws sent so far

  private:
    bool send(const std::string& text);
    std::vector<std::string> columns_;
    double rate_;
    int fd_ = -1;
    pid_t pid_ = -1;
    std::vector<double> t_;
    std::vector<std::vector<double>> values_;  // one series per column
    std::chrono::steady_clock::time_point last_draw_;
    long drawn_ = 0;
    bool dirty_ = false;
};

/// Where gnuplot's X11 driver lives, or empty when this gnuplot has none.
std::string gnuplotX11Driver();

}  // namespace osclab
