#include "log/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace haptel::log {

std::FILE* open_output_file(const std::string& path) {
  // O_NONBLOCK: opening a FIFO nobody reads fails (ENXIO) instead of waiting; cleared below.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == ELOOP) throw OutputError(path + ": is a symbolic link; haptel does not write through links");
    if (errno == ENXIO) throw OutputError(path + ": is a FIFO; haptel writes regular files only");
    throw OutputError(path + ": cannot create: " + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw OutputError(path + ": is not a regular file; haptel writes regular files only");
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::FILE* f = ::fdopen(fd, "w");
  if (f == nullptr) {
    ::close(fd);
    throw OutputError(path + ": cannot open: " + std::strerror(errno));
  }
  std::setvbuf(f, nullptr, _IONBF, 0);
  return f;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = open_output_file(tmp);
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int error = written ? 0 : errno;
  if (std::fclose(f) != 0 || !written) {
    ::unlink(tmp.c_str());
    throw OutputError(tmp + ": cannot write: " + std::strerror(error ? error : errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw OutputError("cannot rename " + tmp + " to " + path + ": " + std::strerror(e));
  }
}

}  // namespace haptel::log
