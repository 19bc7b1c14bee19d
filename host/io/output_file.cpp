#include "io/output_file.h"

#include <climits>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <sys/stat.h>
#include <unistd.h>

#include "errors.h"
#include "io/input_file.h"

namespace hairvk {

namespace {

// The directory an output goes into, as the system names it.
std::string directoryOf(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

size_t nameLimit(const std::string& dir) {
  const long limit = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  return limit > 0 ? size_t(limit) : size_t(NAME_MAX);
}

}  // namespace

std::string temporaryPathFor(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string suffix = ".tmp-" + std::to_string(::getpid());
  std::string name = p.filename().string();
  const size_t limit = nameLimit(directoryOf(path));
  if (1 + name.size() + suffix.size() > limit) name.resize(limit > 1 + suffix.size() ? limit - 1 - suffix.size() : 0);
  return (p.parent_path() / ("." + name + suffix)).string();
}

void checkOutput(const std::string& path, const std::vector<std::string>& inputs) {
  if (path.empty()) throw InputError("empty output file name");
  const std::string dir = directoryOf(path);
  const std::string name = std::filesystem::path(path).filename().string();
  if (name.empty() || name == "." || name == "..") throw InputError(path + ": expected an output file name, not a directory");
  if (name.size() > nameLimit(dir))
    throw InputError(path + ": the file name is " + std::to_string(name.size()) + " bytes, more than the " +
                     std::to_string(nameLimit(dir)) + " its directory allows");
  struct stat status {};
  if (::stat(dir.c_str(), &status) != 0 || !S_ISDIR(status.st_mode))
    throw InputError(path + ": the output directory does not exist");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) throw InputError(path + ": the output directory is not writable");
  if (::stat(path.c_str(), &status) == 0 && S_ISDIR(status.st_mode))
    throw InputError(path + ": is a directory, expected an output file name");
  // The rename would replace a FIFO or a device (as root, /dev/null) with
  // the image.
  if (::stat(path.c_str(), &status) == 0 && !S_ISREG(status.st_mode))
    throw InputError(path + ": " + regularFileProblem(path) + ", expected an output file name (a new or regular file)");
  FileIdentity output;
  if (!fileIdentity(path, output)) return;
  for (const std::string& input : inputs) {
    FileIdentity identity;
    if (fileIdentity(input, identity) && identity == output)
      throw InputError(path + ": the output is the same file as the input " + input + ", which it would overwrite");
  }
}

void writeFileAtomically(const std::string& path, const std::string& contents) {
  const std::string temporary = temporaryPathFor(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot open for writing");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw InputError(path + ": write failed");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw InputError(path + ": cannot rename the finished file into place");
  }
}

}  // namespace hairvk
