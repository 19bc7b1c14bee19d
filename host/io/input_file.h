// Every file hairvk reads goes through here, from the command line or named
// by a scene: it must be a regular file after following symlinks (a FIFO
// would block the read forever, /dev/zero would never end), it is opened
// without blocking, and its size is checked against a limit before a byte
// is read. Filesystem failures (a symlink loop, a name too long) are bad
// input naming the path, never an escaping std::filesystem exception.
#pragma once

#include <cstdint>
#include <string>

namespace hairvk {

// Sizes above which a file is refused before it is read: far above any real
// input of the kind, and a bound on what a wrong file can make hairvk
// allocate.
constexpr uint64_t kMaxSceneFileBytes = uint64_t(64) << 20;
constexpr uint64_t kMaxCsvFileBytes = uint64_t(1) << 30;
constexpr uint64_t kMaxObjFileBytes = uint64_t(2) << 30;
constexpr uint64_t kMaxPbrtFileBytes = uint64_t(2) << 30;
constexpr uint64_t kMaxHairFileBytes = uint64_t(4) << 30;
constexpr uint64_t kMaxExrFileBytes = uint64_t(4) << 30;

// Why `path` is not a regular file one could read ("no such file", "is a
// directory", "not a regular file (a FIFO)", "File name too long", ...), or
// empty if it is one. Never throws.
std::string regularFileProblem(const std::string& path);

// The bytes of the regular file `path`. Throws InputError
// "PATH: cannot open DESCRIPTION: REASON" (description e.g. "the scene
// file") when it is not a regular file, cannot be opened or read, or holds
// more than maxBytes.
std::string readInputFile(const std::string& path, const std::string& description, uint64_t maxBytes);

// As readInputFile, every check included, but only the first `count` bytes
// (all of a shorter file): a header, read before deciding to read the rest.
std::string readInputFileStart(const std::string& path, const std::string& description, uint64_t maxBytes,
                               uint64_t count);

// The identity of an existing file (device and inode), for refusing an
// output that is the same file as an input under another spelling.
struct FileIdentity {
  uint64_t device = 0;
  uint64_t inode = 0;
  bool operator==(const FileIdentity&) const = default;
};
// False when `path` does not exist (or cannot be examined).
bool fileIdentity(const std::string& path, FileIdentity& identity);

}  // namespace hairvk
