#pragma once
// The shell on a terminal (osclab shell with a terminal on stdin): line editing, history across
// sessions and tab completion through libedit (BSD; its readline interface), and the few words a
// person at a terminal wants that a script does not (docs/shell.md, "On a terminal"). Scripts,
// pipes and `osclab run` never come here.

#include <optional>
#include <string>

namespace osclab::terminal {

/// The history file: $OSCLAB_HISTORY if set, else ~/.osclab_history; empty when there is no
/// home to put it in.
std::string historyPath();

/// At most this many lines are kept in the history file.
constexpr int kHistoryLines = 1000;

/// One terminal session's line editor. Reads the history file on construction and writes it
/// (bounded) on destruction.
class LineEditor {
  public:
    LineEditor();
    ~LineEditor();
    LineEditor(const LineEditor&) = delete;
    LineEditor& operator=(const LineEditor&) = delete;

    /// The next line, without its newline (added to the history when not blank); nullopt at
    /// end of input (Ctrl-D).
    std::optional<std::string> readLine(const char* prompt);

  private:
    std::string history_;
};

}  // namespace osclab::terminal
