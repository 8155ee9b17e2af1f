#include "Terminal.h"

#include <editline/readline.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "shell/Shell.h"

namespace osclab::terminal {

namespace {

// The commands whose argument is a file: completed with file names.
bool takesFile(const std::string& command) {
    return command == "load" || command == "startgather" || command == "plant";
}

// readline's generator: the command names that start with `text`, one per call.
char* commandGenerator(const char* text, int state) {
    static std::vector<std::string> names;
    static std::size_t next = 0;
    if (state == 0) {
        names = Shell::commandNames();
        next = 0;
    }
    const std::size_t n = std::strlen(text);
    while (next < names.size()) {
        const std::string& name = names[next++];
        if (name.compare(0, n, text) == 0) return strdup(name.c_str());
    }
    return nullptr;
}

// The first word: a command name; after load, startgather or plant, a file name.
char** complete(const char* text, int start, int /*end*/) {
    const std::string line(rl_line_buffer, static_cast<std::size_t>(start));
    const std::size_t b = line.find_first_not_of(' ');
    if (b == std::string::npos) return rl_completion_matches(text, commandGenerator);
    const std::string command = line.substr(b, line.find(' ', b) - b);
    if (takesFile(command)) return rl_completion_matches(text, rl_filename_completion_function);
    rl_attempted_completion_over = 1;  // nothing to complete: no file names after other words
    return nullptr;
}

}  // namespace

std::string historyPath() {
    if (const char* p = std::getenv("OSCLAB_HISTORY"); p && *p) return p;
    if (const char* home = std::getenv("HOME"); home && *home)
        return std::string(home) + "/.osclab_history";
    return {};
}

LineEditor::LineEditor() : history_(historyPath()) {
    rl_readline_name = "osclab";
    rl_attempted_completion_function = complete;
    using_history();
    stifle_history(kHistoryLines);
    if (!history_.empty()) read_history(history_.c_str());  // absent the first time: fine
}

LineEditor::~LineEditor() {
    if (!history_.empty()) {
        stifle_history(kHistoryLines);
        write_history(history_.c_str());  // a history that cannot be written is not worth a word
    }
}

std::optional<std::string> LineEditor::readLine(const char* prompt) {
    char* raw = readline(prompt);
    if (raw == nullptr) return std::nullopt;
    std::string line(raw);
    std::free(raw);
    if (line.find_first_not_of(" \t") != std::string::npos) add_history(line.c_str());
    return line;
}

}  // namespace osclab::terminal
