#include "io/Files.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <limits>

namespace osclab::io {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const char* what, const fs::path& path, int error) {
    throw FileError(std::string("cannot ") + what + " " + path.string() + ": " +
                    std::strerror(error));
}

// Every byte of `text` to `fd`, through partial writes and signals; false with errno set when
// the OS refuses the rest.
bool writeAll(int fd, std::string_view text) {
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n == 0) errno = EIO;
            return false;
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    return true;
}

// Everything `fd` holds, through signals, then closed; stops once past `max_bytes` (the caller
// sees the text longer than that). Throws FileError, the file closed, when a read fails.
std::string readAndClose(int fd, const fs::path& path, std::uintmax_t max_bytes,
                         std::size_t expected) {
    std::string text;
    text.reserve(expected);
    char buf[65536];
    while (text.size() <= max_bytes) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int error = errno;
            ::close(fd);
            fail("read", path, error);
        }
        if (n == 0) break;
        text.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fd);
    return text;
}

// "64 MiB": a limit as a person reads it.
std::string sizeText(std::uintmax_t bytes) {
    if (bytes >= (std::uintmax_t{1} << 30) && bytes % (std::uintmax_t{1} << 30) == 0)
        return std::to_string(bytes >> 30) + " GiB";
    if (bytes >= (std::uintmax_t{1} << 20)) return std::to_string(bytes >> 20) + " MiB";
    return std::to_string(bytes) + " bytes";
}

// The refusal of a file whose status is `st`, or "" when it may be read.
std::string refusal(const fs::path& path, const char* what, const struct stat& st,
                    std::uintmax_t max_bytes) {
    const std::string name = path.string() + ": ";
    if (S_ISDIR(st.st_mode)) return name + "is a folder, not a " + what;
    if (!S_ISREG(st.st_mode)) {
        const char* kind = S_ISFIFO(st.st_mode)                         ? "a FIFO"
                           : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                           : S_ISSOCK(st.st_mode)                       ? "a socket"
                                                                        : "not a regular file";
        return name + "is " + kind + ", not a " + what + " (osclab reads only regular files)";
    }
    if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
        return name + "is " + sizeText(static_cast<std::uintmax_t>(st.st_size)) + ", over the " +
               sizeText(max_bytes) + " limit for a " + what;
    }
    return "";
}

[[noreturn]] void refuseMissing(const fs::path& path, const char* what, int error) {
    throw InputError(path.string() + ": cannot read the " + what + ": " + std::strerror(error));
}

}  // namespace

void requireNoNul(const fs::path& path, const char* what) {
    if (path.native().find('\0') != std::string::npos) {
        throw InputError(std::string("the ") + what + "'s path holds a NUL character");
    }
}

void requireInputFile(const fs::path& path, const char* what, std::uintmax_t max_bytes) {
    struct stat st {};
    if (path.empty()) throw InputError(std::string("no ") + what + " named (an empty path)");
    requireNoNul(path, what);
    if (::stat(path.c_str(), &st) != 0) refuseMissing(path, what, errno);
    const std::string no = refusal(path, what, st, max_bytes);
    if (!no.empty()) throw InputError(no);
}

std::string readInput(const fs::path& path, const char* what, std::uintmax_t max_bytes) {
    if (path.empty()) throw InputError(std::string("no ") + what + " named (an empty path)");
    requireNoNul(path, what);
    // O_NONBLOCK: opening a FIFO with no writer returns at once (and is refused below).
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) refuseMissing(path, what, errno);
    struct stat st {};
    std::string no;
    if (::fstat(fd, &st) != 0) no = path.string() + ": cannot read the " + what;
    if (no.empty()) no = refusal(path, what, st, max_bytes);
    if (!no.empty()) {
        ::close(fd);
        throw InputError(no);
    }
    std::string text = readAndClose(fd, path, max_bytes, static_cast<std::size_t>(st.st_size));
    if (text.size() > max_bytes) {  // it grew while being read
        throw InputError(path.string() + ": grew past the " + sizeText(max_bytes) +
                         " limit for a " + what + " while being read");
    }
    return text;
}

void writeWhole(const fs::path& path, std::string_view text) {
    const fs::path part = path.string() + ".part" + std::to_string(::getpid());
    const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) fail("write", path, errno);
    int error = 0;
    if (!writeAll(fd, text)) error = errno;
    if (::close(fd) != 0 && error == 0) error = errno;
    if (error == 0 && ::rename(part.c_str(), path.c_str()) != 0) error = errno;
    if (error != 0) {
        ::unlink(part.c_str());
        fail("write", path, error);
    }
}

std::string readWhole(const fs::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail("read", path, errno);
    return readAndClose(fd, path, std::numeric_limits<std::uintmax_t>::max(), 0);
}

std::string sha256File(const fs::path& path) {
    const std::string bytes = readWhole(path);
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int size = 0;
    if (EVP_Digest(bytes.data(), bytes.size(), digest, &size, EVP_sha256(), nullptr) != 1)
        throw FileError("cannot compute the SHA-256 of " + path.string());
    static const char* hex = "0123456789abcdef";
    std::string out;
    for (unsigned int i = 0; i < size; ++i) {
        out += hex[digest[i] >> 4];
        out += hex[digest[i] & 15];
    }
    return out;
}

LineFile::LineFile(const fs::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) fail("write", path, errno);
}

LineFile::LineFile(LineFile&& other) noexcept
    : fd_(other.fd_), path_(std::move(other.path_)), size_(other.size_) {
    other.fd_ = -1;
}

LineFile& LineFile::operator=(LineFile&& other) noexcept {
    if (this != &other) {
        if (fd_ >= 0) ::close(fd_);
        fd_ = other.fd_;
        path_ = std::move(other.path_);
        size_ = other.size_;
        other.fd_ = -1;
    }
    return *this;
}

LineFile::~LineFile() {
    if (fd_ >= 0) ::close(fd_);
}

void LineFile::append(std::string_view text) {
    if (fd_ < 0) throw std::logic_error("LineFile::append: " + path_.string() + " is closed");
    if (writeAll(fd_, text)) {
        size_ += static_cast<off_t>(text.size());
        return;
    }
    const int error = errno;
    // What the OS took of a line it could not take whole is cut off again: the file ends with
    // its last whole line.
    if (::ftruncate(fd_, size_) == 0) ::lseek(fd_, size_, SEEK_SET);
    fail("write", path_, error);
}

void LineFile::close() {
    if (fd_ < 0) return;
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail("write", path_, errno);
}

void reportFileSizeLimitAsError() { std::signal(SIGXFSZ, SIG_IGN); }

}  // namespace osclab::io
