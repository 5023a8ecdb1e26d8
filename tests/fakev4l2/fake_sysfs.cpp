#include "fake_sysfs.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <string_view>
#include <vector>

#include "fake_config.hpp"
#include "fake_device.hpp"

namespace shadescan::fakev4l2 {
namespace {

// Where a UVC camera's sysfs device sits: a USB device (9-1) and its video-control interface
// (9-1:1.0), under a host controller that real sysfs does not have, so nothing real is shadowed.
constexpr char kRoot[] = "/sys/devices/platform/fakev4l2_hcd.0";
constexpr char kUsbDevice[] = "/sys/devices/platform/fakev4l2_hcd.0/usb9/9-1";
constexpr char kInterface[] = "/sys/devices/platform/fakev4l2_hcd.0/usb9/9-1/9-1:1.0";

struct Tree {
  std::map<std::string, std::string> files;
  std::map<std::string, std::string> links;  // absolute link -> absolute target
  std::set<std::string> directories;
};

std::string char_dev(unsigned major, unsigned minor) {
  return "/sys/dev/char/" + std::to_string(major) + ":" + std::to_string(minor);
}

std::string uevent(unsigned major, unsigned minor, const std::string& devname) {
  return "MAJOR=" + std::to_string(major) + "\nMINOR=" + std::to_string(minor) +
         "\nDEVNAME=" + devname + "\n";
}

Tree build_tree() {
  Tree tree;
  const FakeConfig config = read_fake_config();
  if (config.device.empty() || !device_present(config)) return tree;
  const std::string interface = kInterface;
  const std::string video = interface + "/video4linux/video99";
  const std::string media = interface + "/media99";
  tree.links[char_dev(kVideoMajor, kVideoMinor)] = video;
  tree.links[char_dev(kMediaMajor, kMediaMinor)] = media;
  tree.links[video + "/device"] = interface;
  tree.links[media + "/device"] = interface;
  tree.links[std::string(kMediaDevicesDir) + "/media99"] = media;
  tree.files[video + "/uevent"] = uevent(kVideoMajor, kVideoMinor, kVideoNode + 5);
  tree.files[video + "/name"] = "Fake UVC Camera\n";
  tree.files[media + "/uevent"] = uevent(kMediaMajor, kMediaMinor, "media99");
  tree.files[media + "/model"] = "Fake UVC Camera\n";
  tree.files[interface + "/bInterfaceClass"] = "0e\n";  // USB video class
  tree.files[interface + "/bInterfaceNumber"] = "00\n";
  const std::string usb = kUsbDevice;
  // Linux Foundation's vendor id with a product id it does not assign: plainly not real.
  tree.files[usb + "/idVendor"] = "1d6b\n";
  tree.files[usb + "/idProduct"] = "fa4e\n";
  tree.files[usb + "/product"] = "Fake UVC Camera\n";
  tree.files[usb + "/removable"] = "removable\n";
  // The ACPI node of the USB port, as on a PC: libcamera builds the camera id from it.
  tree.files[usb + "/firmware_node/path"] = "\\_SB_.PCI0.XHC_.RHUB.HS09\n";
  for (const auto& [path, text] : tree.files) {
    for (auto slash = path.rfind('/'); slash != 0 && slash != std::string::npos;
         slash = path.rfind('/', slash - 1)) {
      tree.directories.insert(path.substr(0, slash));
    }
  }
  return tree;
}

// Resolves the path component by component, following the tree's links as the kernel follows
// sysfs symlinks (so "device/../idVendor" is the USB device's file). `via_link`: a link was used.
std::string resolve(const Tree& tree, std::string_view path, bool* via_link) {
  std::vector<std::string> parts;
  std::vector<std::string> pending;
  for (std::size_t start = 0; start <= path.size();) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    pending.emplace_back(path.substr(start, end - start));
    start = end + 1;
  }
  std::reverse(pending.begin(), pending.end());
  int hops = 0;
  while (!pending.empty()) {
    std::string part = std::move(pending.back());
    pending.pop_back();
    if (part.empty() || part == ".") continue;
    if (part == "..") {
      if (!parts.empty()) parts.pop_back();
      continue;
    }
    parts.push_back(std::move(part));
    std::string joined;
    for (const std::string& p : parts) joined += "/" + p;
    const auto link = tree.links.find(joined);
    if (link == tree.links.end() || ++hops > 40) continue;
    *via_link = true;
    parts.clear();
    const std::string& target = link->second;
    std::vector<std::string> target_parts;
    for (std::size_t start = 1; start <= target.size();) {
      const std::size_t end = std::min(target.find('/', start), target.size());
      target_parts.push_back(target.substr(start, end - start));
      start = end + 1;
    }
    for (auto it = target_parts.rbegin(); it != target_parts.rend(); ++it) pending.push_back(*it);
  }
  std::string joined;
  for (const std::string& p : parts) joined += "/" + p;
  return joined.empty() ? "/" : joined;
}

bool in_sys(const char* path) { return path != nullptr && std::strncmp(path, "/sys/", 5) == 0; }

}  // namespace

bool fake_active() { return std::getenv("FAKEV4L2_DEVICE") != nullptr; }

bool camera_present() {
  const FakeConfig config = read_fake_config();
  return !config.device.empty() && device_present(config);
}

std::optional<std::string> sysfs_realpath(const char* path, bool* ours) {
  *ours = false;
  if (!in_sys(path) || !fake_active()) return std::nullopt;
  const Tree tree = build_tree();
  bool via_link = false;
  std::string resolved = resolve(tree, path, &via_link);
  *ours = via_link || resolved.rfind(kRoot, 0) == 0;
  if (!*ours) return std::nullopt;
  if (tree.files.count(resolved) == 0 && tree.directories.count(resolved) == 0) {
    errno = ENOENT;
    return std::nullopt;
  }
  return resolved;
}

std::optional<SysfsNode> sysfs_lookup(const char* path, bool* ours) {
  std::optional<std::string> resolved = sysfs_realpath(path, ours);
  if (!resolved) return std::nullopt;
  const Tree tree = build_tree();
  if (const auto file = tree.files.find(*resolved); file != tree.files.end()) {
    return SysfsNode{false, file->second};
  }
  return SysfsNode{true, {}};
}

bool sysfs_is_link(const char* path) {
  if (!in_sys(path) || !fake_active()) return false;
  const Tree tree = build_tree();
  return tree.links.count(path) != 0;
}

}  // namespace shadescan::fakev4l2
