#pragma once
// Files that are whole (docs/architecture.md, "Files"). Every write, flush and close is checked;
// a file is replaced only by a complete copy (written beside it, then renamed over it); a file
// of lines that cannot take the next line is cut back to its last whole line. A failure is one
// FileError naming the file and the operating system's reason ("cannot write out/run.csv: No
// space left on device"). Plain POSIX calls: no stream buffers that fail later, unseen.

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace osclab::io {

/// A file that cannot be written or read: what() names it and the OS error.
class FileError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// An input file osclab will not read (bad input, exit code 2): not there, a folder, not a
/// regular file (a FIFO, a device, a socket: reading one could block or never end) or over its
/// size limit. what() is one line naming the file.
class InputError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// The largest text file osclab reads as input: a script, a scene, a model file (YAML or URDF),
/// a sidecar, a sweep spec, a force profile (docs/shell.md, "Files osclab reads").
inline constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{64} << 20;  // 64 MiB
/// The largest gather file `osclab plot` and the studies read back.
inline constexpr std::uintmax_t kMaxGatherBytes = std::uintmax_t{4} << 30;  // 4 GiB

/// Throws InputError when `path` holds a NUL character (from Python, a sidecar): the OS would cut
/// it short there and read or write another file.
void requireNoNul(const std::filesystem::path& path, const char* what);

/// Throws InputError unless `path` names a regular file (links followed) of at most `max_bytes`;
/// `what` names its kind in the message ("scene file"). For readers that open the path
/// themselves (urdfdom, yaml-cpp).
void requireInputFile(const std::filesystem::path& path, const char* what,
                      std::uintmax_t max_bytes = kMaxInputBytes);

/// The whole text of the input file `path`, checked as requireInputFile checks it, on the file
/// it opened (opened without blocking, so a FIFO is refused, not waited on), and read no further
/// than `max_bytes`. Throws InputError, or FileError when a read fails.
std::string readInput(const std::filesystem::path& path, const char* what,
                      std::uintmax_t max_bytes = kMaxInputBytes);

/// Writes `text` to `path` whole: into PATH.partPID beside it, every write and the close checked,
/// then renamed over PATH (atomic on one file system). On failure the part is removed, PATH is as
/// it was, and FileError is thrown.
void writeWhole(const std::filesystem::path& path, std::string_view text);

/// The whole text of `path`. Throws FileError when it cannot be opened or read.
std::string readWhole(const std::filesystem::path& path);

/// The SHA-256 of the file `path`'s bytes, 64 lowercase hex digits (OpenSSL's). Throws FileError
/// when it cannot be read.
std::string sha256File(const std::filesystem::path& path);

/// A file written a line (or several) at a time, each append() reaching the OS at once, so that
/// a run cut short by an error or a signal leaves every line it wrote.
class LineFile {
  public:
    LineFile() = default;
    /// Creates `path` (replacing what is there). Throws FileError.
    explicit LineFile(const std::filesystem::path& path);
    LineFile(LineFile&& other) noexcept;
    LineFile& operator=(LineFile&& other) noexcept;
    LineFile(const LineFile&) = delete;
    LineFile& operator=(const LineFile&) = delete;
    ~LineFile();  ///< closes; close() is the checked way

    /// Appends `text` (whole lines). When the OS takes only part of it (a full disk, a file-size
    /// limit) the file is cut back to its size before the call, so that it still ends with a
    /// whole line, and FileError is thrown.
    void append(std::string_view text);
    /// Closes the file, checked. Throws FileError.
    void close();
    bool isOpen() const { return fd_ >= 0; }
    const std::filesystem::path& path() const { return path_; }
    off_t size() const { return size_; }  ///< bytes of whole lines written

  private:
    int fd_ = -1;
    std::filesystem::path path_;
    off_t size_ = 0;
};

/// A write past the process's file-size limit (ulimit -f) then fails with EFBIG, which osclab
/// reports like a full disk, instead of the default SIGXFSZ killing the process. Each main
/// calls it first.
void reportFileSizeLimitAsError();

}  // namespace osclab::io
