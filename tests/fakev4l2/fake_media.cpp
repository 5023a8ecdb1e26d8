#include "fake_media.hpp"

#include <linux/media.h>
#include <linux/version.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "fake_sysfs.hpp"
#include "real_libc.hpp"
#include "user_copy.hpp"

namespace shadescan::fakev4l2 {
namespace {

// Object ids as the kernel's media_gobj_gen_id makes them: the type in the top byte.
constexpr std::uint32_t id(std::uint32_t type, std::uint32_t local) { return type << 24 | local; }
constexpr std::uint32_t kEntity = 0, kPad = 1, kLink = 2, kInterface = 3;

// uvcvideo's graph for a camera with one processing unit: the camera terminal (a sensor
// entity) feeds the processing unit, which feeds the streaming terminal, whose entity is the
// video node (the only one with an interface: UVC units get no subdev nodes).
struct Topology {
  std::vector<media_v2_entity> entities;
  std::vector<media_v2_interface> interfaces;
  std::vector<media_v2_pad> pads;
  std::vector<media_v2_link> links;
};

media_v2_entity entity(std::uint32_t local, const char* name, std::uint32_t function,
                       std::uint32_t flags) {
  media_v2_entity e{};
  e.id = id(kEntity, local);
  std::memcpy(e.name, name, std::min(std::strlen(name), sizeof e.name - 1));
  e.function = function;
  e.flags = flags;
  return e;
}

media_v2_pad pad(std::uint32_t local, std::uint32_t entity_local, std::uint32_t index,
                 std::uint32_t flags) {
  media_v2_pad p{};
  p.id = id(kPad, local);
  p.entity_id = id(kEntity, entity_local);
  p.index = index;
  p.flags = flags;
  return p;
}

media_v2_link link(std::uint32_t local, std::uint32_t source, std::uint32_t sink,
                   std::uint32_t flags) {
  media_v2_link l{};
  l.id = id(kLink, local);
  l.source_id = source;
  l.sink_id = sink;
  l.flags = flags;
  return l;
}

const Topology& topology() {
  static const Topology graph = [] {
    Topology t;
    t.entities.push_back(entity(1, "Fake UVC Camera", MEDIA_ENT_F_IO_V4L, MEDIA_ENT_FL_DEFAULT));
    t.entities.push_back(entity(3, "Camera 1", MEDIA_ENT_F_CAM_SENSOR, 0));
    t.entities.push_back(entity(5, "Processing 2", MEDIA_ENT_F_PROC_VIDEO_PIXEL_FORMATTER, 0));
    t.pads.push_back(pad(2, 1, 0, MEDIA_PAD_FL_SINK));
    t.pads.push_back(pad(4, 3, 0, MEDIA_PAD_FL_SOURCE));
    t.pads.push_back(pad(6, 5, 0, MEDIA_PAD_FL_SINK));
    t.pads.push_back(pad(7, 5, 1, MEDIA_PAD_FL_SOURCE));
    const std::uint32_t data =
        MEDIA_LNK_FL_DATA_LINK | MEDIA_LNK_FL_ENABLED | MEDIA_LNK_FL_IMMUTABLE;
    t.links.push_back(link(8, id(kPad, 4), id(kPad, 6), data));
    t.links.push_back(link(9, id(kPad, 7), id(kPad, 2), data));
    media_v2_interface node{};
    node.id = id(kInterface, 10);
    node.intf_type = MEDIA_INTF_T_V4L_VIDEO;
    node.devnode.major = kVideoMajor;
    node.devnode.minor = kVideoMinor;
    t.interfaces.push_back(node);
    t.links.push_back(
        link(11, node.id, id(kEntity, 1),
             MEDIA_LNK_FL_INTERFACE_LINK | MEDIA_LNK_FL_ENABLED | MEDIA_LNK_FL_IMMUTABLE));
    return t;
  }();
  return graph;
}

void copy_name(char* out, std::size_t size, const char* text) {
  std::memset(out, 0, size);
  std::memcpy(out, text, std::min(std::strlen(text), size - 1));
}

int device_info(media_device_info& info) {
  std::memset(&info, 0, sizeof info);
  copy_name(info.driver, sizeof info.driver, "uvcvideo");
  copy_name(info.model, sizeof info.model, "Fake UVC Camera");
  copy_name(info.bus_info, sizeof info.bus_info, "usb-fakev4l2_hcd.0-1");
  // The media API version is the kernel's: 6.1 has entity flags and pad indices in G_TOPOLOGY.
  info.media_version = KERNEL_VERSION(6, 1, 0);
  info.driver_version = info.media_version;
  info.hw_revision = 0x0100;  // bcdDevice
  return 0;
}

// Copies one array out as media_device_get_topology does: only when the caller gave an array,
// and ENOSPC when the array is too small; the counts are always the true ones.
template <typename T>
int copy_array(const std::vector<T>& items, __u64 pointer, std::uint32_t capacity) {
  if (pointer == 0) return 0;
  if (capacity < items.size()) return -ENOSPC;
  return user_copy(reinterpret_cast<void*>(pointer), items.data(), items.size() * sizeof(T), false);
}

int g_topology(media_v2_topology& topo) {
  const Topology& t = topology();
  topo.topology_version = 1;  // the graph never changes
  int rc = copy_array(t.entities, topo.ptr_entities, topo.num_entities);
  if (rc == 0) rc = copy_array(t.interfaces, topo.ptr_interfaces, topo.num_interfaces);
  if (rc == 0) rc = copy_array(t.pads, topo.ptr_pads, topo.num_pads);
  if (rc == 0) rc = copy_array(t.links, topo.ptr_links, topo.num_links);
  topo.num_entities = static_cast<__u32>(t.entities.size());
  topo.num_interfaces = static_cast<__u32>(t.interfaces.size());
  topo.num_pads = static_cast<__u32>(t.pads.size());
  topo.num_links = static_cast<__u32>(t.links.size());
  return rc;
}

// The legacy enumeration (media API before G_TOPOLOGY), for tools such as media-ctl.
int enum_entities(media_entity_desc& desc) {
  const Topology& t = topology();
  const bool next = (desc.id & MEDIA_ENT_ID_FLAG_NEXT) != 0;
  const std::uint32_t wanted = desc.id & ~MEDIA_ENT_ID_FLAG_NEXT;
  const media_v2_entity* found = nullptr;
  for (const media_v2_entity& e : t.entities) {
    if (next ? e.id > wanted && (found == nullptr || e.id < found->id) : e.id == wanted) found = &e;
  }
  if (found == nullptr) return -EINVAL;
  std::memset(&desc, 0, sizeof desc);
  desc.id = found->id;
  copy_name(desc.name, sizeof desc.name, found->name);
  desc.type = found->function;
  desc.flags = found->flags;
  for (const media_v2_pad& p : t.pads) desc.pads += p.entity_id == found->id;
  for (const media_v2_link& l : t.links) {
    if ((l.flags & MEDIA_LNK_FL_LINK_TYPE) != MEDIA_LNK_FL_DATA_LINK) continue;
    for (const media_v2_pad& p : t.pads)
      desc.links += p.id == l.source_id && p.entity_id == found->id;
  }
  if (found->function == MEDIA_ENT_F_IO_V4L) {
    desc.dev.major = kVideoMajor;
    desc.dev.minor = kVideoMinor;
  }
  return 0;
}

}  // namespace

std::string lock_file_for(const std::string& device) {
  const char* tmp = std::getenv("TMPDIR");
  std::string name = device;
  std::replace(name.begin(), name.end(), '/', '_');
  return std::string{tmp != nullptr && *tmp != '\0' ? tmp : "/tmp"} + "/fakev4l2-" + name + ".lock";
}

FakeMedia::FakeMedia(const FakeConfig& config)
    : lock_path_(lock_file_for(config.device)), plug_(plug_state(config.device)) {
  std::lock_guard lock(plug_.mutex);
  generation_ = plug_.generation;
}

FakeMedia::~FakeMedia() {
  if (lock_fd_ >= 0) real::close(lock_fd_);  // drops this process's lock, as closing the node
}

int FakeMedia::lock(int cmd, off_t length) {
  // Open only while locked: a real node's lock costs no file, and fd counts stay comparable.
  if (lock_fd_ < 0) {
    if (cmd == F_ULOCK) return 0;
    lock_fd_ = real::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
    if (lock_fd_ < 0) return -errno;
  }
  // lockf's own mapping onto fcntl record locks (the libc lockf calls fcntl internally).
  struct flock range {};
  range.l_whence = SEEK_CUR;
  range.l_len = length;
  int op = F_SETLK;
  switch (cmd) {
    case F_ULOCK:
      real::close(lock_fd_);  // releases this process's locks on the file
      lock_fd_ = -1;
      return 0;
    case F_LOCK:
      range.l_type = F_WRLCK;
      op = F_SETLKW;
      break;
    case F_TLOCK:
      range.l_type = F_WRLCK;
      break;
    case F_TEST:
      range.l_type = F_WRLCK;
      if (fcntl(lock_fd_, F_GETLK, &range) != 0) return -errno;
      return range.l_type == F_UNLCK || range.l_pid == getpid() ? 0 : -EACCES;
    default:
      return -EINVAL;
  }
  if (fcntl(lock_fd_, op, &range) == 0) return 0;
  const int error = errno;
  real::close(lock_fd_);
  lock_fd_ = -1;
  return -error;
}

int FakeMedia::ioctl(unsigned long request, void* arg) {
  {
    std::lock_guard lock(plug_.mutex);
    if (plug_.generation != generation_) return -ENODEV;
  }
  switch (request) {
    case MEDIA_IOC_DEVICE_INFO:
      return device_info(*static_cast<media_device_info*>(arg));
    case MEDIA_IOC_G_TOPOLOGY:
      return g_topology(*static_cast<media_v2_topology*>(arg));
    case MEDIA_IOC_ENUM_ENTITIES:
      return enum_entities(*static_cast<media_entity_desc*>(arg));
    case MEDIA_IOC_SETUP_LINK:
      return -EINVAL;  // every UVC link is immutable
    default:
      return -ENOTTY;
  }
}

}  // namespace shadescan::fakev4l2
