#pragma once
// A private single-node Slurm cluster on loopback for one test (scripts/slurm/loopback-cluster.sh:
// its own munge key and socket, slurmctld and slurmd on 127.0.0.1 on free ports, all state under
// the test's folder). Stopped when it goes out of scope; stop() says whether every daemon it
// started has ended.
#include <signal.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "support/RunCommand.h"

#ifndef OSCLAB_SOURCE_DIR
#error "OSCLAB_SOURCE_DIR must name the source tree"
#endif

namespace osclab::testing {

class LoopbackCluster {
  public:
    explicit LoopbackCluster(std::string dir) : dir_(std::move(dir)) {
#ifdef OSCLAB_NO_CLUSTER_TESTS
        error_ = "the cluster tests are off (-DOSCLAB_TEST_CLUSTER=OFF)";
        return;
#endif
        const CommandResult r = runProgram("bash", script() + " start " + dir_);
        if (r.code != 0) {
            error_ = r.err.substr(0, r.err.find('\n'));
            if (error_.empty())
                error_ = "loopback-cluster.sh exited with " + std::to_string(r.code);
            return;
        }
        std::ifstream pids(dir_ + "/pids");
        for (long pid = 0; pids >> pid;) pids_.push_back(pid);
    }
    ~LoopbackCluster() { stop(); }
    LoopbackCluster(const LoopbackCluster&) = delete;
    LoopbackCluster& operator=(const LoopbackCluster&) = delete;

    bool up() const { return error_.empty(); }
    /// Why the cluster did not come up (one line).
    const std::string& error() const { return error_; }
    const std::vector<long>& pids() const { return pids_; }
    /// A command run with this cluster's SLURM_CONF: `run("sbatch --wrap true")`.
    CommandResult run(const std::string& command) const {
        return runProgram("env SLURM_CONF=" + dir_ + "/slurm.conf", command);
    }

    /// The state of job ID (scontrol's JobState: PENDING, RUNNING, COMPLETED, FAILED, ...), once
    /// it has ended or `timeout` has passed.
    std::string waitForJob(const std::string& id, std::chrono::seconds timeout) const {
        const auto until = std::chrono::steady_clock::now() + timeout;
        std::string state;
        do {
            const std::string out = run("scontrol show job -o " + id).out;
            const auto at = out.find("JobState=");
            state = at == std::string::npos ? "UNKNOWN"
                                            : out.substr(at + 9, out.find(' ', at) - at - 9);
            if (state != "PENDING" && state != "RUNNING" && state != "COMPLETING" &&
                state != "CONFIGURING")
                return state;
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        } while (std::chrono::steady_clock::now() < until);
        return state;
    }

    /// Stops the daemons by their pids; true when every one has ended (gone, or a zombie awaiting
    /// its new parent).
    bool stop() {
        if (pids_.empty()) return true;
        runProgram("bash", script() + " stop " + dir_);
        bool all_ended = true;
        for (long pid : pids_) all_ended = all_ended && ended(pid);
        pids_.clear();
        return all_ended;
    }

  private:
    static std::string script() {
        return std::string(OSCLAB_SOURCE_DIR) + "/scripts/slurm/loopback-cluster.sh";
    }
    static bool ended(long pid) {
        if (::kill(static_cast<pid_t>(pid), 0) != 0) return true;
        std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
        std::string p, name, state;
        stat >> p >> name >> state;
        return state == "Z";
    }

    std::string dir_, error_;
    std::vector<long> pids_;
};

}  // namespace osclab::testing
