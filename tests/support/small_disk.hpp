// A small file system of a test's own, for a store that runs out of space or turns read-only:
// tmpfs in a private mount namespace (so that nothing outside the test sees it), unmounted when
// the test ends. Mounting needs CAP_SYS_ADMIN; where it is refused the test skips.
//
//   SmallDisk disk(path("disk"), "6m");
//   if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: skipped";
//   disk.resize("64m");  disk.make_read_only();
#pragma once

#include <sched.h>
#include <sys/mount.h>

#include <filesystem>
#include <string>

namespace swh::testing {

class SmallDisk {
 public:
  SmallDisk(std::string where, const std::string& size) : where_(std::move(where)) {
    std::filesystem::create_directories(where_);
    mounted_ = ::unshare(CLONE_NEWNS) == 0 &&
               ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) == 0 &&
               ::mount("tmpfs", where_.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(where_.c_str(), MNT_DETACH);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;

  bool mounted() const { return mounted_; }
  bool resize(const std::string& size) { return remount(0, "size=" + size); }
  bool make_read_only() { return remount(MS_RDONLY, ""); }

 private:
  bool remount(unsigned long flags, const std::string& options) {
    return ::mount("tmpfs", where_.c_str(), "tmpfs", MS_REMOUNT | flags, options.c_str()) == 0;
  }
  std::string where_;
  bool mounted_ = false;
};

}  // namespace swh::testing
