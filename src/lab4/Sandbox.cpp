// The child processes of a student's code (lab4/Sandbox.h).
#include "lab4/Sandbox.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <thread>

namespace osclab::lab4 {

namespace {

namespace fs = std::filesystem;

const char* kBwrap = "/usr/bin/bwrap";

// The system's folders a program needs, read-only: its libraries, Python's, the loader's cache.
const std::vector<std::string> kSystem = {"/usr",         "/etc/ld.so.cache", "/etc/alternatives",
                                          "/etc/python3", "/etc/python3.11",  "/etc/localtime"};

std::vector<std::string> bwrapPrefix(const std::string& writable,
                                     const std::vector<std::string>& readable) {
    std::vector<std::string> a = {kBwrap,          "--unshare-net", "--unshare-ipc",
                                  "--unshare-pid", "--unshare-uts", "--die-with-parent",
                                  "--new-session", "--dev",         "/dev",
                                  "--proc",        "/proc",         "--tmpfs",
                                  "/tmp"};
    std::set<std::string> seen;
    const auto bind = [&](const std::string& path, bool write) {
        std::error_code ec;
        if (path.empty() || !fs::exists(path, ec) || !seen.insert(path).second) return;
        a.insert(a.end(), {write ? "--bind" : "--ro-bind", path, path});
    };
    for (const std::string& s : kSystem) bind(s, false);
    // Debian's merged /usr: /bin, /lib, /lib64 are links into it
    for (const char* l : {"bin", "sbin", "lib", "lib64"}) {
        std::error_code ec;
        if (fs::is_symlink(std::string("/") + l, ec))
            a.insert(a.end(), {"--symlink", std::string("usr/") + l, std::string("/") + l});
    }
    for (const std::string& r : readable) bind(r, false);
    bind(writable, true);
    a.insert(a.end(), {"--chdir", writable, "--"});
    return a;
}

[[noreturn]] void childExec(const std::vector<std::string>& argv, const std::string& writable,
                            const std::string& log, const SandboxLimits& limits) {
    ::setpgid(0, 0);
    const auto limit = [](int what, rlim_t v) {
        const rlimit r{v, v};
        ::setrlimit(what, &r);
    };
    limit(RLIMIT_CPU, static_cast<rlim_t>(limits.cpu_seconds));
    limit(RLIMIT_AS, limits.memory_bytes);
    limit(RLIMIT_FSIZE, limits.file_bytes);
    limit(RLIMIT_CORE, 0);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::close(fd);
    }
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, 0);
    if (::chdir(writable.c_str()) != 0) ::_exit(126);
    ::setenv("OPENBLAS_NUM_THREADS", "1", 1);
    ::setenv("OMP_NUM_THREADS", "1", 1);
    std::vector<char*> v;
    for (const std::string& s : argv) v.push_back(const_cast<char*>(s.c_str()));
    v.push_back(nullptr);
    ::execv(v[0], v.data());
    const char* why = std::strerror(errno);
    (void)!::write(2, "cannot run the child: ", 22);
    (void)!::write(2, why, std::strlen(why));
    (void)!::write(2, "\n", 1);
    ::_exit(127);
}

// Waits for the child, killing its group at the wall-clock limit.
SandboxResult waitFor(pid_t pid, const SandboxLimits& limits) {
    SandboxResult r;
    const auto start = std::chrono::steady_clock::now();
    int status = 0;
    while (true) {
        const pid_t w = ::waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        if (w < 0 && errno != EINTR) break;
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (elapsed > limits.wall_seconds && !r.timed_out) {
            r.timed_out = true;
            ::kill(-pid, SIGKILL);
            ::kill(pid, SIGKILL);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(-pid, SIGKILL);  // whatever it left behind in its group
    r.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    return r;
}

SandboxResult spawn(const std::vector<std::string>& argv, const std::string& writable,
                    const std::string& log, const SandboxLimits& limits) {
    const pid_t pid = ::fork();
    if (pid < 0) {
        SandboxResult r;
        r.exit_code = 127;
        return r;
    }
    if (pid == 0) childExec(argv, writable, log, limits);
    ::setpgid(pid, pid);
    return waitFor(pid, limits);
}

}  // namespace

std::string SandboxResult::ending() const {
    if (timed_out) return "did not end within its wall-clock limit (killed)";
    // bubblewrap, the namespace's first process, exits with 128 + N for a child ended by signal N
    const int sig =
        signal != 0 ? signal : (exit_code > 128 && exit_code < 128 + 65 ? exit_code - 128 : 0);
    if (sig == SIGXCPU || sig == SIGKILL) return "ran out of its CPU time (killed)";
    if (sig != 0) {
        const char* d = ::strsignal(sig);
        return "crashed: signal " + std::to_string(sig) + (d ? std::string(" (") + d + ")" : "");
    }
    return "exited with " + std::to_string(exit_code);
}

const std::string& confinement() {
    static const std::string how = [] {
        std::error_code ec;
        if (!fs::exists(kBwrap, ec)) return std::string("limits only (bubblewrap not installed)");
        const std::string dir = fs::temp_directory_path().string() + "/osclab-bwrap-probe-" +
                                std::to_string(::getpid());
        fs::create_directories(dir, ec);
        std::vector<std::string> argv = bwrapPrefix(dir, {});
        argv.push_back("/usr/bin/true");
        SandboxLimits l;
        l.wall_seconds = 20;
        const SandboxResult r = spawn(argv, dir, dir + "/probe.log", l);
        fs::remove_all(dir, ec);
        if (r.exit_code == 0) return std::string("bubblewrap");
        return std::string("limits only (bubblewrap cannot make a namespace here: ") + r.ending() +
               ")";
    }();
    return how;
}

SandboxResult runSandboxed(const std::vector<std::string>& argv, const std::string& writable,
                           const std::vector<std::string>& readable, const std::string& log,
                           const SandboxLimits& limits, bool confine) {
    std::error_code ec;
    fs::create_directories(writable, ec);
    std::vector<std::string> full;
    if (confine && confinement() == "bubblewrap") full = bwrapPrefix(writable, readable);
    full.insert(full.end(), argv.begin(), argv.end());
    return spawn(full, writable, log, limits);
}

Connected spawnConnected(const std::vector<std::string>& argv, const std::string& writable,
                         const std::vector<std::string>& readable, const std::string& log,
                         const SandboxLimits& limits) {
    std::error_code ec;
    fs::create_directories(writable, ec);
    std::vector<std::string> full;
    if (confinement() == "bubblewrap") full = bwrapPrefix(writable, readable);
    full.insert(full.end(), argv.begin(), argv.end());
    int down[2], up[2];
    if (::pipe(down) != 0 || ::pipe(up) != 0) throw std::runtime_error("cannot make a pipe");
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("cannot start a child");
    if (pid == 0) {
        // out of the way of 3 and 4 first, then there
        const int in = ::fcntl(down[0], F_DUPFD, 10), out = ::fcntl(up[1], F_DUPFD, 10);
        ::dup2(in, 3);
        ::dup2(out, 4);
        for (int fd : {down[0], down[1], up[0], up[1], in, out})
            if (fd != 3 && fd != 4) ::close(fd);
        childExec(full, writable, log, limits);
    }
    ::setpgid(pid, pid);
    ::close(down[0]);
    ::close(up[1]);
    ::signal(SIGPIPE, SIG_IGN);  // a child that has gone is a write error, not our end
    Connected c;
    c.pid = pid;
    c.to_child = down[1];
    c.from_child = up[0];
    return c;
}

}  // namespace osclab::lab4
