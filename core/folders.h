/// Output folders on disk (docs/design.md section 2.6): the normal form of an --out path, the
/// hidden staging sibling a command writes into, parents created for it and removed again when
/// the command fails, stale staging folders of dead processes, and exclusive folder locks.
#pragma once

#include <string>

namespace viomc::core {

/// `dir` absolute and lexically normal, without trailing separators ("out/" is "out"); "" when
/// it names no folder ("", "/").
std::string NormalFolderPath(const std::string& dir);

/// The staging sibling of the normal folder path `target` for this process:
/// PARENT/.NAME.partial-PID.
std::string StagingPath(const std::string& target);

/// Creates the missing parents of `path`; returns the outermost one it created ("" when none), so
/// that RemoveCreatedParents can take them back. Throws nothing (check the parent afterwards).
std::string CreateParents(const std::string& path);

/// Removes the empty folders from the parent of `path` up to `outermost` (CreateParents' result);
/// does nothing when `outermost` is "".
void RemoveCreatedParents(const std::string& path, const std::string& outermost);

/// Removes the staging siblings .NAME.partial-PID of `target` that a process left behind when it
/// was killed: only folders whose PID is a number naming no live process here and that no one
/// holds locked (HoldFolderLock). Returns how many it removed.
int RemoveStaleStaging(const std::string& target);

/// An advisory lock (flock) held until destruction. Locking a folder opens it; an exclusive lock
/// of a file creates it if needed, a shared one needs it to exist.
class FolderLock {
 public:
  FolderLock() = default;
  ~FolderLock();
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  enum class Result { kLocked, kHeld, kUnsupported };
  /// Takes the lock on `path` (a folder, or a lock file created if missing) without waiting:
  /// kLocked, kHeld when another process holds it, kUnsupported when the file system cannot
  /// lock (the lock then protects nothing and the caller decides).
  Result Lock(const std::string& path, bool shared = false);
  void Unlock();

 private:
  int fd_ = -1;
};

}  // namespace viomc::core
