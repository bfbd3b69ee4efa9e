// The board of umockdev_board.h. usbdevfs as the kernel presents it to
// libusb: SUBMITURB hands over a URB (its buffer resolved through umockdev,
// so a client in another process works too), REAPURBNDELAY returns one
// finished URB or EAGAIN, DISCARDURB cancels (reaped with -ENOENT), and a
// halted endpoint fails every URB with -EPIPE until CLEAR_HALT.
#include "umockdev_board.h"
#include "device/board_sequencer.h"

#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>
#include <umockdev.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

namespace stickies::dmd_board {

int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

namespace {

constexpr uint8_t kEpOut = 0x01, kEpIn = 0x81;

std::string hexBytes(const std::vector<uint8_t>& b) {
  std::string s;
  char h[3];
  for (uint8_t v : b) {
    std::snprintf(h, sizeof h, "%02x", v);
    s += h;
  }
  return s;
}

// Device descriptor + one configuration: interface 0, vendor class, bulk
// OUT 0x01 and bulk IN 0x81 of 512 bytes (high speed), as the board has.
std::vector<uint8_t> descriptors(uint16_t vid, uint16_t pid) {
  auto lo = [](uint16_t v) { return static_cast<uint8_t>(v & 0xFF); };
  auto hi = [](uint16_t v) { return static_cast<uint8_t>(v >> 8); };
  return {
      18, 1, 0x00, 0x02, 0, 0, 0, 64, lo(vid), hi(vid), lo(pid), hi(pid), 0x00, 0x01, 1, 2, 3, 1,  // device
      9, 2, 32, 0, 1, 1, 0, 0x80, 50,                                                             // configuration
      9, 4, 0, 0, 2, 0xFF, 0, 0, 0,                                                               // interface 0
      7, 5, kEpOut, 2, 0x00, 0x02, 0,                                                             // bulk OUT
      7, 5, kEpIn, 2, 0x00, 0x02, 0,                                                              // bulk IN
  };
}

std::vector<uint8_t> stringDescriptor(const std::string& s) {
  std::vector<uint8_t> d = {static_cast<uint8_t>(2 + 2 * s.size()), 3};
  for (char c : s) {
    d.push_back(static_cast<uint8_t>(c));
    d.push_back(0);
  }
  return d;
}

}  // namespace

// One URB the host submitted, with umockdev's local copies of the struct
// and of its buffer (written back to the host when it is reaped).
struct PendingUrb {
  UMockdevIoctlData* urb = nullptr;  // owned reference
  UMockdevIoctlData* buffer = nullptr;
  std::string devnode;
  gulong client_addr = 0;
  uint8_t type = 0, endpoint = 0;
  int status = 0, actual = 0;
  ~PendingUrb() {
    if (buffer) g_object_unref(buffer);
    if (urb) g_object_unref(urb);
  }
  usbdevfs_urb* get() { return reinterpret_cast<usbdevfs_urb*>(urb->data); }
  uint8_t* data() { return buffer ? buffer->data : nullptr; }
  int length() const { return buffer ? buffer->data_len : 0; }
};

struct UmockdevBoard::Impl {
  Options opt;
  UMockdevTestbed* testbed = nullptr;
  UMockdevIoctlBase* handler = nullptr;
  GMainContext* ctx = nullptr;
  GMainLoop* loop = nullptr;
  std::thread thread;

  mutable std::mutex mu;
  bool plugged = false;
  int devnum = 1;
  std::string devnode, syspath;
  std::deque<std::unique_ptr<PendingUrb>> done, pending_in, pending_out, discarded;

  // The board's own state.
  device::BoardSequencer sequencer;  // what is on the mirrors since which binary frame
  UmockdevBoard::Mirrors shown;      // mirrors_from_show: the same, from show()
  bool shown_known = false;          // mirrors_from_show: no status before the first show()
  // mirrors_from_show: every show() is reported, in order, one status each
  // (a board's status FIFO): coalescing two would hide the first state.
  std::deque<UmockdevBoard::Mirrors> to_report;
  int64_t last_frame_seq = 0;        // of the last valid command received
  std::vector<device::BoardCommand> fresh;  // valid commands not taken yet
  uint32_t last_link_seq = 0, status_seq = 0, rejected = 0, faults = 0;
  int64_t power_on_ns = 0, last_status_ns = 0;
  bool status_due = false;
  bool halted_out = false, halted_in = false, stall_next_out = false, stall_next_in = false, silent = false;
  bool stuck = false;
  std::deque<BadReply> bad_replies;
  std::mt19937 rng{7};

  // What the tests read.
  std::vector<Received> received;
  std::vector<device::BoardStatus> status_sent;
  size_t bad_sent = 0;
  std::map<uint8_t, int> clear_halts;
  int claims = 0;
  uint64_t ioctls = 0, empty_reaps = 0;
  UMockdevIoctlClient* claimed_by = nullptr;  // the open file that holds interface 0 (referenced)
  std::map<unsigned long, int> unknown_ioctls;

  // Runs fn on the loop thread and waits for it.
  void inLoop(const std::function<void()>& fn) {
    struct Call {
      const std::function<void()>* fn;
      std::mutex m;
      std::condition_variable cv;
      bool done = false;
    } call{&fn, {}, {}, false};
    g_main_context_invoke(
        ctx,
        [](gpointer p) -> gboolean {
          auto* c = static_cast<Call*>(p);
          (*c->fn)();
          std::lock_guard<std::mutex> l(c->m);
          c->done = true;
          c->cv.notify_all();
          return G_SOURCE_REMOVE;
        },
        &call);
    std::unique_lock<std::mutex> l(call.m);
    call.cv.wait(l, [&] { return call.done; });
  }

  static gboolean onIoctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer self) {
    return static_cast<Impl*>(self)->handleIoctl(client);
  }

  gboolean handleIoctl(UMockdevIoctlClient* client) {
    const unsigned long request = umockdev_ioctl_client_get_request(client);
    UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
    const std::string node = umockdev_ioctl_client_get_devnode(client);
    std::lock_guard<std::mutex> lock(mu);
    ++ioctls;
    const bool gone = !plugged || node != devnode;  // a stale handle of an unplugged board
    auto finish = [&](long result, int err) { umockdev_ioctl_client_complete(client, result, err); };

    switch (request) {
      case USBDEVFS_GET_CAPABILITIES: {
        if (gone) return finish(-1, ENODEV), TRUE;
        UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(uint32_t), nullptr);
        *reinterpret_cast<uint32_t*>(d->data) = USBDEVFS_CAP_BULK_CONTINUATION | USBDEVFS_CAP_NO_PACKET_SIZE_LIM |
                                                USBDEVFS_CAP_REAP_AFTER_DISCONNECT | USBDEVFS_CAP_ZERO_PACKET;
        g_object_unref(d);
        finish(0, 0);
        return TRUE;
      }
      case USBDEVFS_CLAIMINTERFACE:
      case USBDEVFS_DISCONNECT_CLAIM:
        if (gone) return finish(-1, ENODEV), TRUE;
        // One claimer at a time, as the kernel: another open file gets EBUSY
        // until the holder releases it or closes.
        if (claimed_by && claimed_by != client && umockdev_ioctl_client_get_connected(claimed_by))
          return finish(-1, EBUSY), TRUE;
        if (claimed_by != client) {
          if (claimed_by) g_object_unref(claimed_by);
          claimed_by = static_cast<UMockdevIoctlClient*>(g_object_ref(client));
        }
        ++claims;
        finish(0, 0);
        return TRUE;
      case USBDEVFS_RELEASEINTERFACE:
        if (claimed_by == client) {
          g_object_unref(claimed_by);
          claimed_by = nullptr;
        }
        finish(gone ? -1 : 0, gone ? ENODEV : 0);
        return TRUE;
      case USBDEVFS_SETINTERFACE:
      case USBDEVFS_RESET:
      case USBDEVFS_RESETEP:
        finish(gone ? -1 : 0, gone ? ENODEV : 0);
        return TRUE;
      case USBDEVFS_CLEAR_HALT: {
        if (gone) return finish(-1, ENODEV), TRUE;
        UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(unsigned int), nullptr);
        const auto ep = static_cast<uint8_t>(*reinterpret_cast<unsigned int*>(d->data));
        g_object_unref(d);
        ++clear_halts[ep];
        if (ep == kEpOut) halted_out = false;
        if (ep == kEpIn) halted_in = false;
        finish(0, 0);
        return TRUE;
      }
      case USBDEVFS_GETDRIVER:
      case USBDEVFS_IOCTL:
        finish(-1, gone ? ENODEV : ENODATA);  // no kernel driver bound to a vendor interface
        return TRUE;
      case USBDEVFS_SUBMITURB: return submit(client, arg, node, gone);
      case USBDEVFS_REAPURB:
      case USBDEVFS_REAPURBNDELAY: return reap(client, arg, node, gone);
      case USBDEVFS_DISCARDURB: {
        const gulong addr = *reinterpret_cast<gulong*>(arg->data);
        for (auto* q : {&pending_in, &pending_out})
          for (auto it = q->begin(); it != q->end(); ++it)
            if ((*it)->client_addr == addr) {
              (*it)->status = -ENOENT;
              (*it)->actual = 0;
              discarded.push_back(std::move(*it));
              q->erase(it);
              finish(0, 0);
              return TRUE;
            }
        finish(-1, EINVAL);  // already finished: the host will reap it
        return TRUE;
      }
      default:
        ++unknown_ioctls[request];
        finish(-1, ENOTTY);
        return TRUE;
    }
  }

  gboolean submit(UMockdevIoctlClient* client, UMockdevIoctlData* arg, const std::string& node, bool gone) {
    if (gone) return umockdev_ioctl_client_complete(client, -1, ENODEV), TRUE;
    auto u = std::make_unique<PendingUrb>();
    u->urb = umockdev_ioctl_data_resolve(arg, 0, sizeof(usbdevfs_urb), nullptr);
    if (!u->urb) return umockdev_ioctl_client_complete(client, -1, EFAULT), TRUE;
    u->client_addr = u->urb->client_addr;
    u->devnode = node;
    usbdevfs_urb* urb = u->get();
    u->type = urb->type;
    u->endpoint = urb->endpoint;
    if (urb->buffer_length > 0)
      u->buffer = umockdev_ioctl_data_resolve(u->urb, offsetof(usbdevfs_urb, buffer),
                                              static_cast<gsize>(urb->buffer_length), nullptr);
    if (u->type == USBDEVFS_URB_TYPE_CONTROL) {
      control(*u);
      done.push_back(std::move(u));
    } else if (u->type == USBDEVFS_URB_TYPE_BULK && u->endpoint == kEpOut) {
      if (stuck) {
        pending_out.push_back(std::move(u));
      } else {
        command(*u);
        done.push_back(std::move(u));
      }
    } else if (u->type == USBDEVFS_URB_TYPE_BULK && u->endpoint == kEpIn) {
      if (halted_in) {
        u->status = -EPIPE;
        done.push_back(std::move(u));
      } else {
        pending_in.push_back(std::move(u));
      }
    } else {
      return umockdev_ioctl_client_complete(client, -1, EINVAL), TRUE;
    }
    umockdev_ioctl_client_complete(client, 0, 0);
    return TRUE;
  }

  gboolean reap(UMockdevIoctlClient* client, UMockdevIoctlData* arg, const std::string& node, bool gone) {
    while (!stuck && !pending_out.empty()) {  // unstuck: take the held commands, in order
      command(*pending_out.front());
      done.push_back(std::move(pending_out.front()));
      pending_out.pop_front();
    }
    serveStatus();
    std::unique_ptr<PendingUrb> u;
    for (auto* q : {&discarded, &done})
      for (auto it = q->begin(); it != q->end() && !u; ++it)
        if ((*it)->devnode == node) {
          u = std::move(*it);
          q->erase(it);
          break;
        }
    if (!u) {
      ++empty_reaps;
      return umockdev_ioctl_client_complete(client, -1, gone ? ENODEV : EAGAIN), TRUE;
    }
    usbdevfs_urb* urb = u->get();
    urb->status = u->status;
    urb->actual_length = u->actual;
    UMockdevIoctlData* ptr = umockdev_ioctl_data_resolve(arg, 0, sizeof(void*), nullptr);
    umockdev_ioctl_data_set_ptr(ptr, 0, u->urb);  // *arg = the host's URB, flushed with its buffer
    g_object_unref(ptr);
    umockdev_ioctl_client_complete(client, 0, 0);
    return TRUE;
  }

  // GET_DESCRIPTOR (device, configuration, strings); anything else stalls.
  void control(PendingUrb& u) {
    if (u.length() < 8) {
      u.status = -EPIPE;
      return;
    }
    const uint8_t* s = u.data();
    const int w_value = s[2] | s[3] << 8, w_length = s[6] | s[7] << 8;
    std::vector<uint8_t> reply;
    if (s[0] == 0x80 && s[1] == 6) {
      const int type = w_value >> 8, index = w_value & 0xFF;
      const std::vector<uint8_t> all = descriptors(opt.vid, opt.pid);
      if (type == 1) reply.assign(all.begin(), all.begin() + 18);
      else if (type == 2) reply.assign(all.begin() + 18, all.end());
      else if (type == 3 && index == 0) reply = {4, 3, 0x09, 0x04};
      else if (type == 3 && index == 1) reply = stringDescriptor("stickies");
      else if (type == 3 && index == 2) reply = stringDescriptor("DMD board (umockdev)");
      else if (type == 3 && index == 3) reply = stringDescriptor(opt.serial);
    }
    if (reply.empty()) {
      u.status = -EPIPE;
      return;
    }
    const int n = std::min({static_cast<int>(reply.size()), w_length, u.length() - 8});
    std::memcpy(u.data() + 8, reply.data(), static_cast<size_t>(n));
    u.actual = n;
  }

  void command(PendingUrb& u) {
    if (stall_next_out || halted_out) {
      stall_next_out = false;
      halted_out = true;
      u.status = -EPIPE;
      return;
    }
    Received r;
    r.bytes.assign(u.data(), u.data() + u.length());
    r.recv_ns = nowNs();
    r.error = device::decodeCommand(r.bytes, r.command);
    if (r.error == device::WireError::kOk) {
      // link_seq 1 opens a new session (the host reconnected): not a gap.
      if (r.command.link_seq != last_link_seq + 1 && r.command.link_seq != 1) faults |= device::fault::kSequenceGap;
      last_link_seq = r.command.link_seq;
      last_frame_seq = r.command.frame_seq;
      fresh.push_back(r.command);
      if (!opt.mirrors_from_show)
        sequencer.onCommand(r.command, binaryFrame(r.recv_ns));  // answered once it is on the mirrors
    } else {
      ++rejected;
      faults |= device::fault::kCommandRejected;
      status_due = true;
    }
    if (opt.keep_record) received.push_back(std::move(r));
    u.actual = u.length();
  }

  /// The board's counter at steady time `ns`.
  uint64_t binaryFrame(int64_t ns) const {
    return static_cast<uint64_t>(double(ns - power_on_ns) * 1e-9 * opt.binary_fps);
  }

  // Answers the oldest waiting IN URB when a status is due.
  void serveStatus() {
    const int64_t now = nowNs();
    if (!opt.mirrors_from_show && sequencer.advance(binaryFrame(now))) status_due = true;
    if (silent || pending_in.empty()) return;
    // The rig is the counter: before its first frame no binary frame was shown.
    if (opt.mirrors_from_show && !shown_known) return;
    if (!status_due && now - last_status_ns < int64_t(opt.status_period_ms) * 1000000) return;
    std::unique_ptr<PendingUrb> u = std::move(pending_in.front());
    pending_in.pop_front();
    if (stall_next_in) {
      stall_next_in = false;
      halted_in = true;
      u->status = -EPIPE;
      done.push_back(std::move(u));
      return;
    }
    device::BoardStatus s;
    s.status_seq = ++status_seq;
    if (opt.mirrors_from_show) {
      const UmockdevBoard::Mirrors& shown = to_report.empty() ? this->shown : to_report.front();
      s.binary_frame = shown.binary_frame;
      s.applied_link_seq = last_link_seq;
      s.applied_frame_seq = last_frame_seq;
      s.mode = shown.mode;
      s.shown_frame_seq = shown.frame_seq;
      s.shown_since_binary_frame = shown.since;
      s.sequence_start_binary_frame = shown.sequence_start;
      const int64_t per = opt.binary_per_slot;
      const int64_t n = static_cast<int64_t>(shown.binary_frame) / per - static_cast<int64_t>(shown.sequence_start) / per;
      s.phase = shown.mode != device::BoardMode::kTrack ? device::Phase::kNone
                                                        : (n % 2 == 0 ? device::Phase::kF : device::Phase::kNotF);
    } else {
      s.binary_frame = binaryFrame(now);
      sequencer.fill(s, s.binary_frame);
    }
    s.temperature_centi_c = 4200;
    s.faults = faults;
    s.rejected = rejected;
    device::StatusFrame frame{};
    std::vector<uint8_t> bytes;
    if (device::encode(s, frame) != device::WireError::kOk) throw std::logic_error("fake board: bad status");
    bytes.assign(frame.begin(), frame.end());
    const bool bad = !bad_replies.empty();
    if (bad) {
      corrupt(bad_replies.front(), bytes);
      bad_replies.pop_front();
      --status_seq;  // the host never saw a valid one
      ++bad_sent;
    } else {
      faults &= ~(device::fault::kSequenceGap | device::fault::kCommandRejected);  // "since the last status"
      if (opt.keep_record) status_sent.push_back(s);
      status_due = false;
      if (opt.mirrors_from_show && !to_report.empty()) {
        to_report.pop_front();
        status_due = !to_report.empty();
      }
    }
    last_status_ns = now;
    const int n = std::min(static_cast<int>(bytes.size()), u->length());
    std::memcpy(u->data(), bytes.data(), static_cast<size_t>(n));
    u->actual = n;
    done.push_back(std::move(u));
  }

  void corrupt(BadReply kind, std::vector<uint8_t>& b) {
    switch (kind) {
      case BadReply::kShort: b.resize(10); break;
      case BadReply::kGarbage:
        for (auto& v : b) v = static_cast<uint8_t>(rng());
        break;
      case BadReply::kBadCrc: b[20] ^= 0x01; break;
      case BadReply::kOversized: b.resize(b.size() + 12, 0); break;
      case BadReply::kBadField: {  // HOLD "in effect", with a correct CRC
        b[32] = static_cast<uint8_t>(device::BoardMode::kHold);
        b[33] = static_cast<uint8_t>(device::Phase::kNone);
        const uint32_t crc = device::crc32(std::span<const uint8_t>(b.data(), device::kStatusSize - 4));
        for (int i = 0; i < 4; ++i) b[device::kStatusSize - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
        break;
      }
    }
  }
};

UmockdevBoard::UmockdevBoard(Options options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.opt = std::move(options);
  m.testbed = umockdev_testbed_new();
  if (!umockdev_in_mock_environment()) {
    g_clear_object(&m.testbed);
    throw std::runtime_error("UmockdevBoard needs the umockdev preload: run the test under umockdev-wrapper");
  }
  m.ctx = g_main_context_new();
  m.loop = g_main_loop_new(m.ctx, FALSE);
  m.thread = std::thread([&m] {
    g_main_context_push_thread_default(m.ctx);
    g_main_loop_run(m.loop);
    g_main_context_pop_thread_default(m.ctx);
  });
  // Created and connected on the loop thread, so that its sockets belong
  // to that thread's main context.
  m.inLoop([&m] {
    m.handler = umockdev_ioctl_base_new();
    g_signal_connect(m.handler, "handle-ioctl", G_CALLBACK(&Impl::onIoctl), &m);
  });
}

UmockdevBoard::~UmockdevBoard() {
  Impl& m = *impl_;
  m.inLoop([&m] {
    {
      std::lock_guard<std::mutex> l(m.mu);
      m.done.clear();
      m.pending_in.clear();
      m.pending_out.clear();
      m.discarded.clear();
      if (m.claimed_by) g_object_unref(m.claimed_by);
      m.claimed_by = nullptr;
    }
    g_clear_object(&m.testbed);
    g_clear_object(&m.handler);
  });
  g_main_loop_quit(m.loop);
  m.thread.join();
  g_main_loop_unref(m.loop);
  g_main_context_unref(m.ctx);
}

void UmockdevBoard::plug() {
  Impl& m = *impl_;
  std::string devnode, syspath;
  {
    std::lock_guard<std::mutex> l(m.mu);
    if (m.plugged) return;
    ++m.devnum;
    char node[64], sys[64];
    std::snprintf(node, sizeof node, "/dev/bus/usb/001/%03d", m.devnum);
    std::snprintf(sys, sizeof sys, "/devices/pci0000:00/usb1/1-%d", m.devnum);
    devnode = m.devnode = node;
    syspath = m.syspath = sys;
    m.plugged = true;
    m.sequencer = device::BoardSequencer(m.opt.binary_per_slot);  // power-on state: BLANK
    m.shown_known = false;
    m.to_report.clear();
    m.last_link_seq = 0;
    m.status_seq = 0;
    m.faults = 0;
    m.status_due = false;
    m.halted_in = m.halted_out = false;
    if (m.claimed_by) g_object_unref(m.claimed_by);
    m.claimed_by = nullptr;
    m.power_on_ns = m.last_status_ns = nowNs();
  }
  const std::string desc = hexBytes(descriptors(m.opt.vid, m.opt.pid));
  char vid[8], pid[8];
  std::snprintf(vid, sizeof vid, "%04x", m.opt.vid);
  std::snprintf(pid, sizeof pid, "%04x", m.opt.pid);
  const std::string num = std::to_string(m.devnum);
  const std::string record = "P: " + syspath + "\nN: " + devnode.substr(5) +
                             "\nE: SUBSYSTEM=usb\nE: DEVTYPE=usb_device\nE: DEVNAME=" + devnode +
                             "\nE: BUSNUM=001\nE: DEVNUM=" + devnode.substr(devnode.size() - 3) +
                             "\nE: PRODUCT=" + std::string(vid) + "/" + pid + "/100" +
                             "\nA: busnum=1\\n\nA: devnum=" + num +
                             "\\n\nA: speed=480\\n\nA: bConfigurationValue=1\\n" +
                             "\nA: idVendor=" + vid + "\\n\nA: idProduct=" + pid + "\\n\nA: serial=" + m.opt.serial +
                             "\\n\nH: descriptors=" + desc + "\n";
  // The handler first, so that the device node answers from the moment it appears.
  m.inLoop([&] {
    GError* err = nullptr;
    if (!umockdev_testbed_attach_ioctl(m.testbed, devnode.c_str(), m.handler, &err))
      throw std::runtime_error(std::string("attach_ioctl: ") + (err ? err->message : "?"));
    if (!umockdev_testbed_add_from_string(m.testbed, record.c_str(), &err))
      throw std::runtime_error(std::string("add_from_string: ") + (err ? err->message : "?"));
  });
}

void UmockdevBoard::unplug() {
  Impl& m = *impl_;
  std::string syspath;
  {
    std::lock_guard<std::mutex> l(m.mu);
    if (!m.plugged) return;
    m.plugged = false;
    // What the kernel does on disconnect: every URB in flight ends
    // -ESHUTDOWN and stays reapable; after that every ioctl fails ENODEV.
    for (auto* q : {&m.pending_in, &m.pending_out})
      while (!q->empty()) {
        q->front()->status = -ESHUTDOWN;
        q->front()->actual = 0;
        m.done.push_back(std::move(q->front()));
        q->pop_front();
      }
    syspath = m.syspath;
  }
  m.inLoop([&] { umockdev_testbed_remove_device(m.testbed, ("/sys" + syspath).c_str()); });
}

bool UmockdevBoard::plugged() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->plugged;
}
void UmockdevBoard::stallNextCommand() {
  std::lock_guard<std::mutex> l(impl_->mu);
  impl_->stall_next_out = true;
}
void UmockdevBoard::stallNextStatus() {
  std::lock_guard<std::mutex> l(impl_->mu);
  impl_->stall_next_in = true;
}
void UmockdevBoard::sendBadReply(BadReply kind) {
  std::lock_guard<std::mutex> l(impl_->mu);
  impl_->bad_replies.push_back(kind);
}
void UmockdevBoard::setSilent(bool silent) {
  std::lock_guard<std::mutex> l(impl_->mu);
  impl_->silent = silent;
}
void UmockdevBoard::setStuck(bool stuck) {
  std::lock_guard<std::mutex> l(impl_->mu);
  impl_->stuck = stuck;
}
void UmockdevBoard::show(const Mirrors& m) {
  std::lock_guard<std::mutex> l(impl_->mu);
  impl_->shown = m;
  impl_->shown_known = true;
  if (impl_->to_report.size() >= 256) impl_->to_report.pop_front();  // the host reads none: keep the newest
  impl_->to_report.push_back(m);
  impl_->status_due = true;
  impl_->serveStatus();  // into the IN URB the host keeps pending: reaped at its next poll
}

std::vector<device::BoardCommand> UmockdevBoard::takeCommands() {
  std::lock_guard<std::mutex> l(impl_->mu);
  std::vector<device::BoardCommand> out;
  out.swap(impl_->fresh);
  return out;
}

std::string UmockdevBoard::testbedDir() const {
  gchar* d = umockdev_testbed_get_root_dir(impl_->testbed);
  std::string out = d ? d : "";
  g_free(d);
  return out;
}

std::vector<UmockdevBoard::Received> UmockdevBoard::received() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->received;
}
size_t UmockdevBoard::receivedCount() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->received.size();
}
std::vector<device::BoardStatus> UmockdevBoard::statusSent() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->status_sent;
}
size_t UmockdevBoard::badRepliesSent() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->bad_sent;
}
int UmockdevBoard::clearHalts(uint8_t endpoint) const {
  std::lock_guard<std::mutex> l(impl_->mu);
  auto it = impl_->clear_halts.find(endpoint);
  return it == impl_->clear_halts.end() ? 0 : it->second;
}
int UmockdevBoard::claims() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->claims;
}
int64_t UmockdevBoard::lastStatusNs() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->status_sent.empty() ? 0 : impl_->last_status_ns;
}
uint64_t UmockdevBoard::ioctls() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->ioctls;
}
uint64_t UmockdevBoard::emptyReaps() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->empty_reaps;
}
std::string UmockdevBoard::devnode() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->devnode;
}

}  // namespace stickies::dmd_board
