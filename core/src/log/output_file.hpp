// Opening a trial's output files safely: a new or truncated regular file only. A symbolic link is not
// followed (it would overwrite whatever it points to) and a FIFO or device is refused (a FIFO would block
// the run until someone reads it).
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace haptel::log {

struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The file opened for writing, unbuffered (each fwrite is one write(2) of whole rows). Throws
// OutputError naming the path and why.
std::FILE* open_output_file(const std::string& path);

// Writes `text` to path + ".tmp" and renames it over `path`, so `path` is either the old file or the
// whole new one; the temporary file is removed on failure. Throws OutputError.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace haptel::log
