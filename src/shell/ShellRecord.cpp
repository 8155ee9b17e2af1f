// The shell's recording (gather files through a Recorder, the live plot) and its scripts
// (`load`, runScript). Part of the Shell class (shell/Shell.h); the commands are in Shell.cpp.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/Files.h"
#include "io/Text.h"
#include "shell/CommandTable.h"
#include "shell/LivePlot.h"

namespace osclab {

namespace fs = std::filesystem;

std::string Shell::settingsText() const { return session_->settingsJson(); }

// ---- gather files -------------------------------------------------------------------------------

void Shell::cmdStartGather(const Args& a) {
    expectArgs(a, 1, 3);
    // FILE, then optionally a rate and/or the word overwrite, in either order.
    double rate = simulation().options().servo_rate;
    bool overwrite = false;
    for (std::size_t i = 1; i < a.size(); ++i) {
        if (a[i] == "overwrite") {
            overwrite = true;
            continue;
        }
        rate = ranged(a, i, "RATE");
    }
    const std::string path =
        fs::path(a[0]).is_absolute() ? a[0] : (fs::path(out_dir_) / a[0]).string();
    // The running gather's own file is replaced only on request (it then restarts there).
    if (gather_ && fs::path(path) == fs::path(gather_->path())) {
        if (!overwrite) {
            throw ShellError("startgather: " + path +
                             " is being written (add 'overwrite' to restart it)");
        }
        closeGather();
    }
    // The new file is opened before the running one is closed: a refused startgather changes
    // nothing.
    auto next = std::make_unique<Recorder>(*session_, path, rate, overwrite);
    closeGather();
    next->onRow([this](const GatherRow& r) {
        if (!plot_) return;
        // The live plot's columns, by their place in the gather file's header.
        const std::vector<std::string>& names = gather_->columns();
        const std::vector<double> all = gatherValues(r);
        std::vector<double> v;
        for (const std::string& c : plot_->columns())
            v.push_back(all[static_cast<std::size_t>(std::find(names.begin(), names.end(), c) -
                                                     names.begin())]);
        plot_->add(r.t, v);
    });
    gather_ = std::move(next);
    session_->attach(*gather_);
}

void Shell::cmdStopGather(const Args& a) {
    expectArgs(a, 0, 0);
    closeGather();
}

void Shell::closeGather() {
    if (!gather_) return;
    const std::unique_ptr<Recorder> closing = std::move(gather_);
    session_->detach(*closing);  // its sidecar final: the file is complete
}

// ---- the live plot ------------------------------------------------------------------------------

void Shell::cmdStartPlot(const Args& a) {
    if (a.size() == 0) throw ShellError("startplot: usage: " + std::string(a.command.usage));
    if (!gather_)
        throw ShellError(
            "startplot: no gather file is open (startgather first: it plots its rows)");
    const std::vector<std::string>& columns = gather_->columns();
    for (const std::string& w : a.words)
        if (std::find(columns.begin(), columns.end(), w) == columns.end() || w == "mode")
            throw ShellError("startplot: '" + w + "' is not a gather column (docs/shell.md)");
    plot_.reset();
    try {
        plot_ = std::make_unique<LivePlot>(a.words, plot_rate_);
    } catch (const LivePlotUnavailable& e) {
        // Not an error: the run goes on, recorded in its gather file.
        session_->notes() << "startplot: " << e.what()
                          << "; plot the gather file afterwards (osclab plot)\n";
    }
}

void Shell::cmdStopPlot(const Args& a) {
    expectArgs(a, 0, 0);
    plot_.reset();
}

void Shell::cmdPlotRate(const Args& a) {
    plot_rate_ = rangedValue(a, "HZ");
    if (plot_) plot_->setRate(plot_rate_);
}

// ---- scripts ------------------------------------------------------------------------------------

void Shell::cmdLoad(const Args& a) {
    expectArgs(a, 1, 1);
    if (script_dirs_.size() >= kMaxScriptDepth) {
        throw ShellError("load: scripts nested " + std::to_string(kMaxScriptDepth) +
                         " deep (does a script load itself?)");
    }
    fs::path p = a[0];
    if (p.is_relative() && !script_dirs_.empty()) p = fs::path(script_dirs_.back()) / p;
    std::ostringstream err;
    const ScriptStatus st = runScriptLines(p.string(), err, false, setup_only_);
    if (st.failed != 0) {
        std::string msg = err.str();
        if (!msg.empty() && msg.back() == '\n') msg.pop_back();
        if (st.failure) throw ShellFailure("load: " + msg);  // the scripts around it stop too
        throw ShellError("load: " + msg);
    }
}

int Shell::runScript(const std::string& path, std::ostream& err, bool keep_going) {
    return runScriptLines(path, err, keep_going, false).failed;
}

Shell::ScriptStatus Shell::runScriptLines(const std::string& path, std::ostream& err,
                                          bool keep_going, bool setup_only) {
    ScriptStatus st;
    std::istringstream in;
    try {
        in.str(io::readInput(path, "script (give a .osc file)"));
    } catch (const std::runtime_error& e) {  // not a regular file, too large, unreadable
        const std::string said = e.what(), prefix = path + ": ";
        st.failed = -1;
        st.first_where = path;
        st.first_message = said.rfind(prefix, 0) == 0 ? said.substr(prefix.size()) : said;
        err << io::printable(path) << ": " << io::printable(st.first_message) << "\n";
        return st;
    }
    script_dirs_.push_back(fs::path(path).parent_path().string());
    // setup_only holds for the scripts this one loads too: the first startgather at any depth
    // ends them all.
    const bool outermost = setup_only && !setup_only_;
    if (setup_only) setup_only_ = true;
    int line_no = 0;
    for (std::string line; std::getline(in, line) && !stopped_at_gather_;) {
        ++line_no;
        if (setup_only_ &&
            line.substr(0, line.find('#')).find("startgather") != std::string::npos) {
            stopped_at_gather_ = true;
            break;
        }
        try {
            if (!execute(line)) break;
            // Ctrl-C during a line that runs no time (a scene's build, a plan, a load) stops
            // the script after it, as it stops a wait.
            if (interruptFlag().exchange(false)) throw ShellError(interruptedNow(session_->time()));
        } catch (const std::exception& e) {
            const std::string where = path + ":" + std::to_string(line_no);
            if (isInterruption(e.what())) st.interrupted = true;
            err << io::printable(where) << ": " << io::printable(e.what()) << "\n";
            if (st.failed++ == 0) {
                st.first_where = where;
                st.first_message = e.what();
            }
            // A file the disk does not take stops the script whatever keep_going: the next
            // lines would fail the same way.
            if (dynamic_cast<const ShellFailure*>(&e) != nullptr) {
                st.failure = true;
                break;
            }
            if (st.interrupted) break;  // Ctrl-C ends the script whatever keep_going
            if (!keep_going) break;
        }
    }
    script_dirs_.pop_back();
    if (outermost) setup_only_ = stopped_at_gather_ = false;
    return st;
}

}  // namespace osclab
