#include "atomic_file.hpp"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace phenorig {
namespace {

Result<void> SyncFolderOf(const std::string& path) {
  std::string folder = std::filesystem::path(path).parent_path().string();
  if (folder.empty()) folder = ".";
  const int fd = open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return {};  // the rename is done; only its durability is at stake
  fsync(fd);
  close(fd);
  return {};
}

}  // namespace

Result<void> CommitTempFile(const std::string& tmp, const std::string& path) {
  const int fd = open(tmp.c_str(), O_RDONLY);
  if (fd >= 0) {
    const int rc = fsync(fd);
    const int err = errno;
    close(fd);
    if (rc != 0) {
      std::filesystem::remove(tmp);
      return Fail(ErrorCode::kIo, path + ": cannot write (" + std::strerror(err) + ")");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return Fail(ErrorCode::kIo, path + ": " + ec.message());
  }
  return SyncFolderOf(path);
}

Result<void> WriteFileAtomically(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Fail(ErrorCode::kIo, path + ": cannot create (" + std::strerror(errno) + ")");
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      close(fd);
      unlink(tmp.c_str());
      return Fail(ErrorCode::kIo, path + ": cannot write (" + std::strerror(err) + ")");
    }
    done += static_cast<size_t>(n);
  }
  const int rc = fsync(fd);
  const int err = errno;
  close(fd);
  if (rc != 0) {
    unlink(tmp.c_str());
    return Fail(ErrorCode::kIo, path + ": cannot write (" + std::strerror(err) + ")");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    unlink(tmp.c_str());
    return Fail(ErrorCode::kIo, path + ": " + ec.message());
  }
  return SyncFolderOf(path);
}

Result<unsigned long long> FreeBytes(const std::string& folder) {
  struct statvfs st {};
  if (statvfs(folder.c_str(), &st) != 0) return Fail(ErrorCode::kIo, folder + ": " + std::strerror(errno));
  return static_cast<unsigned long long>(st.f_bavail) * st.f_frsize;
}

}  // namespace phenorig
