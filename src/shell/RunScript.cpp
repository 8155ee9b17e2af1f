#include "shell/RunScript.h"

#include <chrono>

namespace osclab {

RunOutcome runScript(const RobotModel& model, const std::string& script,
                     const RunOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    RunOutcome r;
    r.output = std::make_unique<std::ostringstream>();
    try {
        r.shell = std::make_unique<Shell>(model, *r.output, options.out_dir);
        if (options.interrupt) r.shell->session().useInterruptFlag(*options.interrupt);
        for (const std::string& lib : options.controllers)
            r.shell->session().loadControllers(lib, options.replace);
        for (const std::string& line : options.settings) r.shell->execute(line);
        std::ostringstream err;
        const Shell::ScriptStatus st =
            r.shell->runScriptLines(script, err, false, options.setup_only);
        if (st.failed != 0) {
            r.error = st.first_message;
            r.where = st.first_where;
            r.failure = st.failure;
        }
    } catch (const ShellFailure& e) {  // a setting line, or the shell's own files
        r.error = e.what();
        r.failure = true;
    } catch (const std::exception& e) {
        r.error = e.what();
    }
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
}

}  // namespace osclab
