#include "core/folders.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <system_error>

namespace viomc::core {

namespace fs = std::filesystem;

std::string NormalFolderPath(const std::string& dir) {
  if (dir.empty()) return "";
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(dir), ec).lexically_normal();
  // lexically_normal keeps one trailing separator ("out/" -> ".../out/"): drop it.
  while (p.has_relative_path() && p.filename().empty()) p = p.parent_path();
  if (!p.has_relative_path()) return "";
  return p.string();
}

std::string StagingPath(const std::string& target) {
  const fs::path p(target);
  return (p.parent_path() /
          ("." + p.filename().string() + ".partial-" + std::to_string(static_cast<long>(getpid()))))
      .string();
}

std::string CreateParents(const std::string& path) {
  std::error_code ec;
  fs::path outermost;
  for (fs::path p = fs::path(path).parent_path(); p.has_relative_path(); p = p.parent_path()) {
    if (fs::exists(p, ec)) break;
    outermost = p;
  }
  if (outermost.empty()) return "";
  fs::create_directories(fs::path(path).parent_path(), ec);
  return outermost.string();
}

void RemoveCreatedParents(const std::string& path, const std::string& outermost) {
  if (outermost.empty()) return;
  std::error_code ec;
  for (fs::path p = fs::path(path).parent_path(); p.has_relative_path(); p = p.parent_path()) {
    if (!fs::is_directory(p, ec) || !fs::is_empty(p, ec) || !fs::remove(p, ec)) return;
    if (p == fs::path(outermost)) return;
  }
}

int RemoveStaleStaging(const std::string& target) {
  const fs::path p(target);
  const std::string prefix = "." + p.filename().string() + ".partial-";
  std::error_code ec;
  int removed = 0;
  for (const auto& entry : fs::directory_iterator(p.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || !entry.is_directory(ec)) continue;
    const std::string pid_text = name.substr(prefix.size());
    if (pid_text.empty() || pid_text.size() > 9 ||
        pid_text.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    const long pid = std::stol(pid_text);
    if (pid == static_cast<long>(getpid())) continue;
    if (pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH)) continue;  // alive
    FolderLock lock;  // a process elsewhere (another host on a shared disk) may still hold it
    if (lock.Lock(entry.path().string()) != FolderLock::Result::kLocked) continue;
    fs::remove_all(entry.path(), ec);
    removed += !ec;
  }
  return removed;
}

FolderLock::~FolderLock() { Unlock(); }

FolderLock::FolderLock(FolderLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    Unlock();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

FolderLock::Result FolderLock::Lock(const std::string& path, bool shared) {
  Unlock();
  std::error_code ec;
  const bool folder = fs::is_directory(path, ec);
  const int fd = folder   ? open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)
                 : shared ? open(path.c_str(), O_RDONLY | O_CLOEXEC)
                          : open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Result::kUnsupported;
  if (flock(fd, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    const int error = errno;
    close(fd);
    return error == EWOULDBLOCK ? Result::kHeld : Result::kUnsupported;
  }
  fd_ = fd;
  return Result::kLocked;
}

void FolderLock::Unlock() {
  if (fd_ >= 0) close(fd_);  // closing the last descriptor releases the lock
  fd_ = -1;
}

}  // namespace viomc::core
