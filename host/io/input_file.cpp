#include "io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>

#include "errors.h"

namespace hairvk {

namespace {

std::string fileTypeProblem(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISFIFO(mode)) return "not a regular file (a FIFO)";
  if (S_ISCHR(mode)) return "not a regular file (a character device)";
  if (S_ISBLK(mode)) return "not a regular file (a block device)";
  if (S_ISSOCK(mode)) return "not a regular file (a socket)";
  return "not a regular file";
}

std::string statProblem(int error) { return error == ENOENT ? "no such file" : std::strerror(error); }

// A path with a NUL inside (from a JSON string's \u0000) would name the file
// before the NUL to the system.
bool hasNul(const std::string& path) { return path.find('\0') != std::string::npos; }

// Closes the descriptor on every way out.
struct FileDescriptor {
  int fd;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string regularFileProblem(const std::string& path) {
  if (path.empty()) return "empty file name";
  if (hasNul(path)) return "the file name contains a NUL byte";
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) return statProblem(errno);
  return fileTypeProblem(status.st_mode);
}

std::string readInputFile(const std::string& path, const std::string& description, uint64_t maxBytes) {
  return readInputFileStart(path, description, maxBytes, std::numeric_limits<uint64_t>::max());
}

std::string readInputFileStart(const std::string& path, const std::string& description, uint64_t maxBytes,
                               uint64_t count) {
  auto fail = [&](const std::string& reason) -> void {
    throw InputError(path + ": cannot open " + description + ": " + reason);
  };
  if (const std::string problem = regularFileProblem(path); !problem.empty()) fail(problem);
  // O_NONBLOCK: should a FIFO replace the file after the check, the open
  // does not wait for a writer; fstat then sees what was opened.
  FileDescriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) fail(statProblem(errno));
  struct stat status {};
  if (::fstat(file.fd, &status) != 0) fail(std::strerror(errno));
  if (const std::string problem = fileTypeProblem(status.st_mode); !problem.empty()) fail(problem);
  const uint64_t size = uint64_t(status.st_size);
  if (size > maxBytes)
    fail(std::to_string(size) + " bytes, more than the " + std::to_string(maxBytes) + " such a file may hold");
  const uint64_t wanted = std::min(size, count);
  std::string bytes(wanted, '\0');
  size_t done = 0;
  while (done < wanted) {
    const ssize_t got = ::read(file.fd, bytes.data() + done, wanted - done);
    if (got < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (got < 0) fail(std::string("read error: ") + std::strerror(errno));
    if (got == 0) fail("the file shrank while it was read");
    done += size_t(got);
  }
  return bytes;
}

bool fileIdentity(const std::string& path, FileIdentity& identity) {
  struct stat status {};
  if (hasNul(path) || ::stat(path.c_str(), &status) != 0) return false;
  identity = {uint64_t(status.st_dev), uint64_t(status.st_ino)};
  return true;
}

}  // namespace hairvk
