#pragma once
// The part of sysfs and /dev that device enumeration reads to find the fake camera: the video
// node's and the media node's numbers, their /sys/dev/char entries, and the USB device above
// them. A tree of virtual files, answered only while FAKEV4L2_DEVICE is set and the camera is
// plugged in (an unplugged USB device leaves sysfs). See fakev4l2.cpp for who reads what.

#include <sys/types.h>

#include <optional>
#include <string>

namespace shadescan::fakev4l2 {

// 81 is the V4L2 major; 120 is in a range Documentation/admin-guide/devices.txt reserves for
// local use, so no driver's dynamic major collides with the fake media node.
inline constexpr unsigned kVideoMajor = 81;
inline constexpr unsigned kVideoMinor = 99;
inline constexpr unsigned kMediaMajor = 120;
inline constexpr unsigned kMediaMinor = 99;
// The kernel's names of the nodes (DEVNAME): enumeration opens /dev/video99, while
// FAKEV4L2_DEVICE names the same device as a udev symlink would (v4l-utils insists that a
// video node's DEVNAME is "video<number>", so the alias cannot be the DEVNAME).
inline constexpr char kVideoNode[] = "/dev/video99";
inline constexpr char kMediaNode[] = "/dev/media99";
inline constexpr char kMediaDevicesDir[] = "/sys/subsystem/media/devices";

struct SysfsNode {
  bool directory = false;
  std::string content;  // a file's text
};

// For a path that lies in the fake's tree (after following its symlinks): the node, or nullopt
// with errno = ENOENT when the tree has no such entry (or the camera is unplugged). Paths
// outside the tree: nullopt with errno untouched, `*ours` false.
std::optional<SysfsNode> sysfs_lookup(const char* path, bool* ours);

// realpath() for a path in the fake's tree, or nullopt (errno = ENOENT when it was ours).
std::optional<std::string> sysfs_realpath(const char* path, bool* ours);

// True when lstat of the path should say "symlink" (the entries that are links in sysfs).
bool sysfs_is_link(const char* path);

// FAKEV4L2_DEVICE is set: the fake answers for its paths.
bool fake_active();
// The fake is active and its camera plugged in (applies the replug delay).
bool camera_present();

}  // namespace shadescan::fakev4l2
