#include "io/output_file.h"

#include <cstdio>
#include <fstream>

#include <unistd.h>

#include "errors.h"

namespace hairvk {

void writeFileAtomically(const std::string& path, const std::string& contents) {
  std::string temporary = path + ".tmp-" + std::to_string(::getpid());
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
