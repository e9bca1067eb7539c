#include "image/file_read.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace coray {
namespace {

const ReadLimits kDefaultReadLimits{};
thread_local const ReadLimits* t_read_limits = &kDefaultReadLimits;

const char* file_type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

// An open descriptor, closed on every path out.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

[[noreturn]] void io_error(const std::string& path, const std::string& problem) {
  throw FileReadError(FileReadError::Kind::kIo, path + ": " + problem);
}

// Opens `path` without blocking (O_NONBLOCK: a FIFO with no writer cannot hold the
// open; reads of a regular file ignore the flag), then checks on that descriptor that
// it is a regular file within the limit. Returns the descriptor; *size its size.
int open_regular(const std::string& path, const char* what, const ReadLimits& limits, uint64_t* size) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int error = errno;
    io_error(path, std::string("cannot open ") + what + ": " + (error == ENOENT ? "no such file" : std::strerror(error)));
  }
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    io_error(path, std::string("cannot open ") + what + ": " + std::strerror(error));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    io_error(path, std::string("cannot open ") + what + ": not a regular file (" + file_type_name(st.st_mode) + ")");
  }
  *size = uint64_t(st.st_size);
  if (*size > limits.max_file_bytes) {
    ::close(fd);
    throw FileReadError(FileReadError::Kind::kTooLarge,
                        path + ": " + what + " of " + std::to_string(*size) +
                            " bytes is over the limit max_file_bytes = " + std::to_string(limits.max_file_bytes) +
                            " (device config)");
  }
  return fd;
}

template <class Bytes>
Bytes read_into(const std::string& path, const char* what) {
  const ReadLimits& limits = current_read_limits();
  uint64_t size = 0;
  FileDescriptor fd(open_regular(path, what, limits, &size));
  Bytes bytes;
  bytes.resize(std::size_t(size));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd.get(), reinterpret_cast<char*>(bytes.data()) + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      io_error(path, std::string("cannot read ") + what + ": " + std::strerror(errno));
    }
    if (n == 0) break;  // the file shrank while being read: what is there
    done += std::size_t(n);
  }
  bytes.resize(done);
  return bytes;
}

}  // namespace

const ReadLimits& current_read_limits() { return *t_read_limits; }

ReadLimitsScope::ReadLimitsScope(const ReadLimits& limits) : previous_(t_read_limits) { t_read_limits = &limits; }
ReadLimitsScope::~ReadLimitsScope() { t_read_limits = previous_; }

std::vector<uint8_t> read_regular_file(const std::string& path, const char* what) {
  return read_into<std::vector<uint8_t>>(path, what);
}

std::string read_regular_file_text(const std::string& path, const char* what) {
  return read_into<std::string>(path, what);
}

void check_regular_file(const std::string& path, const char* what) {
  uint64_t size = 0;
  FileDescriptor fd(open_regular(path, what, current_read_limits(), &size));
}

}  // namespace coray
