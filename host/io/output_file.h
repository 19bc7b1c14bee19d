// Outputs are written to a temporary name and renamed into place, so a
// failure never replaces a good file with a broken one.
#pragma once

#include <string>
#include <vector>

namespace hairvk {

// Throws InputError if the file cannot be written.
void writeFileAtomically(const std::string& path, const std::string& contents);

// The name an output is written under before it is renamed to `path`: a
// hidden file beside it, ".NAME.tmp-PID", with NAME shortened as needed to
// keep it within the file system's name limit (so any legal output name
// has a temporary name that fits).
std::string temporaryPathFor(const std::string& path);

// What every command checks for each output before any work: the name fits
// the file system's limit, its directory exists and is writable, it is not
// a directory, a FIFO or a device (an existing output must be a regular file,
// which the rename replaces), and it is not the same file as any of `inputs` (by device
// and inode, so another spelling, a hard link or a symlink of an input is
// caught). Throws InputError naming the output and the problem.
void checkOutput(const std::string& path, const std::vector<std::string>& inputs);

}  // namespace hairvk
