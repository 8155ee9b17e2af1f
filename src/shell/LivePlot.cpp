#include "shell/LivePlot.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

extern char** environ;

namespace osclab {

namespace fs = std::filesystem;

std::string gnuplotX11Driver() {
    // gnuplot looks for gnuplot_x11 in GNUPLOT_DRIVER_DIR, else in its libexec folder.
    std::vector<fs::path> dirs;
    if (const char* d = std::getenv("GNUPLOT_DRIVER_DIR"); d && *d) dirs.emplace_back(d);
    std::error_code ec;
    for (const char* root : {"/usr/lib/gnuplot", "/usr/libexec/gnuplot"}) {
        dirs.emplace_back(root);  // Debian's, and a versioned folder below it elsewhere
        for (const auto& e : fs::directory_iterator(root, ec)) dirs.push_back(e.path());
    }
    for (const fs::path& d : dirs)
        if (fs::exists(d / "gnuplot_x11", ec)) return (d / "gnuplot_x11").string();
    return "";
}

LivePlot::LivePlot(std::vector<std::string> columns, double rate_hz)
    : columns_(std::move(columns)), rate_(rate_hz), values_(columns_.size()) {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0')
        throw LivePlotUnavailable("no display (DISPLAY is not set)");
    if (gnuplotX11Driver().empty())
        throw LivePlotUnavailable("gnuplot has no X11 terminal (Debian's gnuplot-x11 has it)");
    // A socket, not a pipe: send() with MSG_NOSIGNAL reports a gnuplot that has gone instead of
    // raising SIGPIPE in the shell.
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
        throw LivePlotUnavailable("cannot make a socket for gnuplot");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, sv[1], STDIN_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    char* argv[] = {const_cast<char*>("gnuplot"), nullptr};
    const int rc = posix_spawnp(&pid_, "gnuplot", &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    close(sv[1]);
    if (rc != 0) {
        close(sv[0]);
        throw LivePlotUnavailable("gnuplot would not start");
    }
    fd_ = sv[0];
    std::string setup =
        "set terminal x11 noraise title 'osclab: live plot'\n"
        "set xlabel 't (s)'\nset grid\nset key outside below\n";
    send(setup);
    last_draw_ = std::chrono::steady_clock::now() - std::chrono::hours(1);
}

LivePlot::~LivePlot() {
    if (fd_ >= 0) {
        send("exit\n");
        close(fd_);
    }
    if (pid_ <= 0) return;
    for (int i = 0; i < 200; ++i) {  // 2 s
        if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
}

bool LivePlot::send(const std::string& text) {
    std::size_t done = 0;
    while (fd_ >= 0 && done < text.size()) {
        const ssize_t n = ::send(fd_, text.data() + done, text.size() - done, MSG_NOSIGNAL);
        if (n <= 0) {  // gnuplot has gone (its window closed): the run goes on without it
            close(fd_);
            fd_ = -1;
            return false;
        }
        done += static_cast<std::size_t>(n);
    }
    return fd_ >= 0;
}

void LivePlot::add(double t, const std::vector<double>& values) {
    // At most 4000 points a series: past that every other point is dropped (the window keeps
    // the whole run's shape).
    if (t_.size() >= 4000) {
        std::size_t k = 0;
        for (std::size_t i = 0; i < t_.size(); i += 2, ++k) {
            t_[k] = t_[i];
            for (auto& v : values_) v[k] = v[i];
        }
        t_.resize(k);
        for (auto& v : values_) v.resize(k);
    }
    t_.push_back(t);
    for (std::size_t c = 0; c < values_.size() && c < values.size(); ++c)
        values_[c].push_back(values[c]);
    dirty_ = true;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_draw_).count() >= 1.0 / rate_) redraw();
}

void LivePlot::redraw() {
    if (!dirty_ || fd_ < 0 || t_.empty()) return;
    std::string cmd = "plot ";
    for (std::size_t c = 0; c < columns_.size(); ++c)
        // The titles are gather column names (startplot refuses any other word): no user text.
        cmd += std::string(c ? ", " : "") + "'-' using 1:2 with lines lw 2 title '" + columns_[c] +
               "'";
    cmd += "\n";
    char buf[64];
    for (std::size_t c = 0; c < columns_.size(); ++c) {
        for (std::size_t i = 0; i < t_.size(); ++i) {
            const double v = values_[c][i];
            std::snprintf(buf, sizeof buf, "%.9g %.9g\n", t_[i], std::isfinite(v) ? v : 0.0);
            cmd += buf;
        }
        cmd += "e\n";
    }
    if (send(cmd)) ++drawn_;
    dirty_ = false;
    last_draw_ = std::chrono::steady_clock::now();
}

}  // namespace osclab
