// Whole-file reads with a size limit, and atomic writes (temporary file + rename, io/atomic_file.h).
// POSIX calls rather than iostreams so that every failure carries errno's reason.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "salient/io.h"

namespace salient {
namespace {

Status io_error(const std::string& what, const std::string& path, int err) {
  return {StatusCode::kIo, what + " '" + path + "': " + std::strerror(err)};
}

// Closes the descriptor on every return path.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

Expected<std::vector<uint8_t>> read_file(const std::string& path, uint64_t max_bytes) {
  Fd f;
  f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (f.fd < 0) return io_error("cannot open", path, errno);
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) return io_error("cannot stat", path, errno);
  if (S_ISDIR(st.st_mode)) return Status(StatusCode::kIo, "'" + path + "' is a directory, not a file");

  // A regular file's size is known up front, so an oversized one is refused before any read.
  // Pipes and devices report no size: they are read in chunks and stopped past the limit.
  std::vector<uint8_t> bytes;
  if (S_ISREG(st.st_mode)) {
    const auto size = static_cast<uint64_t>(st.st_size);
    if (size > max_bytes)
      return Status(StatusCode::kLimitExceeded, "file '" + path + "' is " + std::to_string(size) +
                                                    " bytes, above the limit of " + std::to_string(max_bytes));
    bytes.reserve(static_cast<size_t>(size));
  }
  uint8_t chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(f.fd, chunk, sizeof chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      return io_error("cannot read", path, errno);
    }
    if (n == 0) break;
    if (bytes.size() + static_cast<uint64_t>(n) > max_bytes)  // the file grew, or is not regular
      return Status(StatusCode::kLimitExceeded,
                    "file '" + path + "' is longer than the limit of " + std::to_string(max_bytes) + " bytes");
    bytes.insert(bytes.end(), chunk, chunk + n);
  }
  return bytes;
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!tmp_.empty() && !committed_) ::unlink(tmp_.c_str());
}

Status AtomicFile::fail(const char* what) {
  const int err = errno;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  Status s = io_error(what, tmp_, err);
  tmp_.clear();
  return s;
}

Status AtomicFile::open(const std::string& path) {
  path_ = path;
  // Same folder as the target, so rename() stays within one file system and is atomic.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  fd_ = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0 && errno == EEXIST) {  // left behind by a crashed process with our pid: ours to reuse
    ::unlink(tmp.c_str());
    fd_ = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  }
  if (fd_ < 0) return io_error("cannot create temporary file", tmp, errno);
  tmp_ = tmp;
  return Status::ok();
}

Status AtomicFile::write(std::span<const uint8_t> bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("cannot write");
    }
    done += static_cast<size_t>(n);
  }
  return Status::ok();
}

Status AtomicFile::commit() {
  // fsync before rename: otherwise a crash can leave the new name pointing at an empty file.
  if (::fsync(fd_) != 0) return fail("cannot flush");
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) return fail("cannot close");
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    tmp_.clear();
    return io_error("cannot rename temporary file to", path_, err);
  }
  committed_ = true;
  return Status::ok();
}

Status write_file_atomic(const std::string& path, const std::vector<uint8_t>& bytes) {
  AtomicFile file;
  SALIENT_RETURN_IF_ERROR(file.open(path));
  SALIENT_RETURN_IF_ERROR(file.write(bytes));
  return file.commit();
}

}  // namespace salient
