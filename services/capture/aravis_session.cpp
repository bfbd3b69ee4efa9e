#include "aravis_session.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include <arv.h>
#include <spdlog/spdlog.h>

namespace stickies::capture {
namespace {

/// The message of `err` (cleared), or `fallback` when there is none.
std::string take(GError*& err, const char* fallback = "unknown error") {
  std::string m = err && err->message ? err->message : fallback;
  g_clear_error(&err);
  return m;
}

/// Throws AravisError("what: message") when `err` is set.
void check(GError*& err, const std::string& what) {
  if (err) throw AravisError(what + ": " + take(err));
}

std::string available(ArvCamera* cam, const char* feature) {
  GError* err = nullptr;
  guint n = 0;
  const char** v = arv_camera_dup_available_enumerations_as_strings(cam, feature, &n, &err);
  g_clear_error(&err);
  std::string out;
  for (guint i = 0; v && i < n; ++i) out += (out.empty() ? "" : ", ") + std::string(v[i]);
  g_free(v);
  return out.empty() ? "none" : out;
}

void setEnum(ArvCamera* cam, const char* feature, const std::string& value) {
  GError* err = nullptr;
  if (!arv_camera_is_feature_available(cam, feature, &err)) {
    g_clear_error(&err);
    throw AravisError(std::string("the camera has no ") + feature);
  }
  if (!arv_camera_is_enumeration_entry_available(cam, feature, value.c_str(), &err)) {
    g_clear_error(&err);
    throw AravisError(std::string(feature) + " '" + value + "' is not available (the camera offers: " +
                      available(cam, feature) + ")");
  }
  arv_camera_set_string(cam, feature, value.c_str(), &err);
  check(err, std::string("setting ") + feature + "=" + value);
}

bool hasFeature(ArvCamera* cam, const char* feature) {
  GError* err = nullptr;
  const bool yes = arv_camera_is_feature_available(cam, feature, &err);
  g_clear_error(&err);
  return yes;
}

void applyOverride(ArvCamera* cam, const std::string& name, const std::string& value) {
  ArvDevice* dev = arv_camera_get_device(cam);
  GError* err = nullptr;
  ArvGcNode* node = arv_device_get_feature(dev, name.c_str());
  if (!node || !ARV_IS_GC_FEATURE_NODE(node))
    throw AravisError("capture.aravis.features: the camera has no feature '" + name + "'");
  if (value == "!execute") {
    arv_device_execute_command(dev, name.c_str(), &err);
  } else {
    arv_gc_feature_node_set_value_from_string(ARV_GC_FEATURE_NODE(node), value.c_str(), &err);
  }
  check(err, "capture.aravis.features: " + name + "=" + value);
}

void configureTrigger(ArvCamera* cam, const AravisConfig& c) {
  // FrameStart is the trigger of one exposure; an AcquisitionStart trigger
  // left on by another program would hold the stream: switch it off.
  if (hasFeature(cam, "TriggerSelector")) {
    GError* err = nullptr;
    if (arv_camera_is_enumeration_entry_available(cam, "TriggerSelector", "AcquisitionStart", &err)) {
      setEnum(cam, "TriggerSelector", "AcquisitionStart");
      setEnum(cam, "TriggerMode", "Off");
    }
    g_clear_error(&err);
    setEnum(cam, "TriggerSelector", "FrameStart");
  }
  if (c.trigger == TriggerMode::kFreeRun) {
    if (hasFeature(cam, "TriggerMode")) setEnum(cam, "TriggerMode", "Off");
    if (c.frame_rate_hz > 0) {
      GError* err = nullptr;
      arv_camera_set_frame_rate(cam, c.frame_rate_hz, &err);
      check(err, "setting the free-run frame rate to " + formatNumber(c.frame_rate_hz) + " Hz");
    }
    return;
  }
  setEnum(cam, "TriggerMode", "On");
  setEnum(cam, "TriggerSource", c.trigger == TriggerMode::kSoftware ? std::string("Software") : c.trigger_source);
  if (hasFeature(cam, "TriggerActivation")) {
    GError* err = nullptr;
    if (arv_camera_is_enumeration_entry_available(cam, "TriggerActivation", "RisingEdge", &err))
      setEnum(cam, "TriggerActivation", "RisingEdge");
    g_clear_error(&err);
  }
}

/// Aravis' stream thread: at its start the priority asked for, directly
/// (root or CAP_SYS_NICE), else through rtkit as Aravis does it; at each
/// completed buffer (its last packet received) the time, in the buffer's stamp.
void onStreamEvent(void* user_data, ArvStreamCallbackType type, ArvBuffer* b) {
  if (type == ARV_STREAM_CALLBACK_TYPE_BUFFER_DONE) {
    if (auto* done = b ? static_cast<std::atomic<int64_t>*>(const_cast<void*>(arv_buffer_get_user_data(b))) : nullptr)
      done->store(g_get_real_time(), std::memory_order_release);
    return;
  }
  const intptr_t priority = reinterpret_cast<intptr_t>(user_data);
  if (type != ARV_STREAM_CALLBACK_TYPE_INIT || priority == 0) return;
  const bool realtime = priority == 2;
  bool ok;
  if (realtime) {
    sched_param sp{};
    sp.sched_priority = 10;
    ok = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0 || arv_make_thread_realtime(10);
  } else {
    ok = setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), -10) == 0 || arv_make_thread_high_priority(-10);
  }
  if (!ok)
    spdlog::warn("capture: aravis: could not make the stream thread {} (needs root, CAP_SYS_NICE or rtkit): it runs "
                 "at normal priority",
                 realtime ? "real-time" : "high priority");
}

void setStreamProperty(ArvStream* s, const char* name, int value) {
  if (!g_object_class_find_property(G_OBJECT_GET_CLASS(s), name))
    throw AravisError(std::string("this Aravis has no stream option '") + name + "'");
  g_object_set(s, name, value, nullptr);
}

/// The receive buffer of this process's UDP socket bound to local `port`
/// set to `bytes` now. Aravis applies its fixed socket buffer only when the
/// first frame's first packet is read, so that frame meets the kernel's
/// default (~208 KB, less than one 640x480 frame) and loses packets when the
/// stream thread wakes late. Aravis keeps the socket private: it is found
/// among our descriptors by its port. False when none matched or the kernel
/// refused.
bool presizeStreamSocket(uint16_t port, int bytes) {
  DIR* d = opendir("/proc/self/fd");
  if (!d) return false;
  bool done = false;
  while (const dirent* e = readdir(d)) {
    char* end = nullptr;
    const long fd = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end != '\0' || fd == dirfd(d)) continue;
    int type = 0;
    socklen_t len = sizeof type;
    if (getsockopt(static_cast<int>(fd), SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) continue;
    sockaddr_in a{};
    len = sizeof a;
    if (getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&a), &len) != 0 || a.sin_family != AF_INET ||
        ntohs(a.sin_port) != port)
      continue;
    done = setsockopt(static_cast<int>(fd), SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) == 0;
    break;
  }
  closedir(d);
  return done;
}

}  // namespace

std::unique_ptr<AravisSession> AravisSession::open(const AravisConfig& c) {
  std::unique_ptr<AravisSession> s(new AravisSession());
  GError* err = nullptr;
  const std::string who = c.device.empty() ? std::string("the first camera found") : "camera '" + c.device + "'";
  s->camera_ = arv_camera_new(c.device.empty() ? nullptr : c.device.c_str(), &err);
  if (!s->camera_) throw AravisError(who + " not found: " + take(err, "no such device"));
  ArvCamera* cam = s->camera_;
  s->gige_ = arv_camera_is_gv_device(cam);
  {
    const char* vendor = arv_camera_get_vendor_name(cam, &err);
    g_clear_error(&err);
    const char* model = arv_camera_get_model_name(cam, &err);
    g_clear_error(&err);
    const char* serial = arv_camera_get_device_serial_number(cam, &err);
    g_clear_error(&err);
    s->description_ = std::string(vendor ? vendor : "?") + " " + (model ? model : "?") + " serial " +
                      (serial ? serial : "?") + (s->gige_ ? " (GigE Vision)" : " (USB3 Vision)");
  }
  // A camera left acquiring by a process that died keeps its settings locked.
  arv_camera_stop_acquisition(cam, &err);
  g_clear_error(&err);

  if (c.binning != 1 || arv_camera_is_binning_available(cam, nullptr)) {
    if (!arv_camera_is_binning_available(cam, &err)) {
      g_clear_error(&err);
      throw AravisError("binning " + std::to_string(c.binning) + " requested, the camera has no binning");
    }
    arv_camera_set_binning(cam, c.binning, c.binning, &err);
    check(err, "setting binning " + std::to_string(c.binning));
  }
  arv_camera_set_pixel_format(cam, ARV_PIXEL_FORMAT_MONO_8, &err);
  if (err) {
    g_clear_error(&err);
    throw AravisError("the camera does not stream Mono8 (PixelFormat offers: " + available(cam, "PixelFormat") + ")");
  }
  arv_camera_set_region(cam, c.offset_x, c.offset_y, c.width, c.height, &err);
  check(err, "setting the region " + std::to_string(c.width) + "x" + std::to_string(c.height) + "+" +
                 std::to_string(c.offset_x) + "+" + std::to_string(c.offset_y));
  int x = 0, y = 0;
  arv_camera_get_region(cam, &x, &y, &s->width_, &s->height_, &err);
  check(err, "reading the region back");
  if (s->width_ != c.width || s->height_ != c.height || x != c.offset_x || y != c.offset_y)
    throw AravisError("the camera set the region " + std::to_string(s->width_) + "x" + std::to_string(s->height_) + "+" +
                      std::to_string(x) + "+" + std::to_string(y) + " instead of " + std::to_string(c.width) + "x" +
                      std::to_string(c.height) + "+" + std::to_string(c.offset_x) + "+" +
                      std::to_string(c.offset_y) + " (check the increments and the sensor size)");

  if (arv_camera_is_exposure_auto_available(cam, nullptr)) {
    arv_camera_set_exposure_time_auto(cam, ARV_AUTO_OFF, &err);
    check(err, "switching ExposureAuto off");
  }
  arv_camera_set_exposure_time(cam, c.exposure_us, &err);
  check(err, "setting the exposure time to " + formatNumber(c.exposure_us) + " us");
  s->exposure_us_ = arv_camera_get_exposure_time(cam, &err);
  g_clear_error(&err);
  if (arv_camera_is_gain_auto_available(cam, nullptr)) {
    arv_camera_set_gain_auto(cam, ARV_AUTO_OFF, &err);
    check(err, "switching GainAuto off");
  }
  arv_camera_set_gain(cam, c.gain, &err);
  check(err, "setting the gain to " + formatNumber(c.gain));
  s->gain_ = arv_camera_get_gain(cam, &err);
  g_clear_error(&err);

  configureTrigger(cam, c);
  for (const auto& [name, value] : c.features) applyOverride(cam, name, value);
  if (hasFeature(cam, "AcquisitionMode")) setEnum(cam, "AcquisitionMode", "Continuous");
  // line_status without the chunk would fall back to projector_state on
  // every frame: refused, so that a config meant for a wired F/~F line does
  // not run silently without it.
  if (c.pattern_source == PatternSource::kLineStatus) {
    const bool chunks = arv_camera_are_chunks_available(cam, nullptr);
    if (!chunks || !hasFeature(cam, c.line_chunk.c_str()))
      throw AravisError("capture.aravis.pattern_source: line_status reads the F/~F line from the chunk '" +
                        c.line_chunk + "' (capture.aravis.line_status.chunk), and this camera has " +
                        (chunks ? "no such chunk" : "no chunk data") +
                        " (the Aravis fake GigE cameras send none: use projector_state)");
  }

  if (s->gige_) {
    if (c.packet_size > 0) {
      arv_camera_gv_set_packet_size(cam, c.packet_size, &err);
      check(err, "setting the GigE packet size to " + std::to_string(c.packet_size));
    } else {
      arv_camera_gv_auto_packet_size(cam, &err);
      g_clear_error(&err);  // a camera without test packets keeps its own size
    }
    // As root, Aravis reads the stream with a packet (AF_PACKET) socket;
    // measured on loopback it lost frames, the plain UDP socket did not.
    const bool disable = c.packet_socket == "off" || (c.packet_socket == "auto" && geteuid() == 0);
    arv_camera_gv_set_stream_options(cam, disable ? ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED
                                                  : ARV_GV_STREAM_OPTION_NONE);
  }
  const guint payload = arv_camera_get_payload(cam, &err);
  check(err, "reading the payload size");
  const intptr_t priority = c.stream_priority == "realtime" ? 2 : c.stream_priority == "high" ? 1 : 0;
  s->stream_ = arv_camera_create_stream(cam, &onStreamEvent, reinterpret_cast<void*>(priority), &err);
  if (!s->stream_) throw AravisError("creating the stream: " + take(err));
  if (ARV_IS_GV_STREAM(s->stream_)) {
    setStreamProperty(s->stream_, "socket-buffer",
                      c.socket_buffer_fixed ? ARV_GV_STREAM_SOCKET_BUFFER_FIXED : ARV_GV_STREAM_SOCKET_BUFFER_AUTO);
    setStreamProperty(s->stream_, "socket-buffer-size", c.socket_buffer_bytes);
    setStreamProperty(s->stream_, "packet-resend",
                      c.packet_resend ? ARV_GV_STREAM_PACKET_RESEND_ALWAYS : ARV_GV_STREAM_PACKET_RESEND_NEVER);
    setStreamProperty(s->stream_, "packet-timeout", c.packet_timeout_us);
    setStreamProperty(s->stream_, "frame-retention", c.frame_retention_us);
    if (c.socket_buffer_fixed && !presizeStreamSocket(arv_gv_stream_get_port(ARV_GV_STREAM(s->stream_)),
                                                      c.socket_buffer_bytes))
      spdlog::warn("capture: aravis: the stream socket's buffer could not be set before the first frame (Aravis "
                   "sets it at that frame's first packet)");
  }
  // Preallocated and touched now: first touches of fresh pages cost on the
  // frame path (DESIGN, measured facts).
  s->done_utime_.reserve(static_cast<size_t>(c.buffers));
  for (int i = 0; i < c.buffers; ++i) {
    s->done_utime_.push_back(std::make_unique<std::atomic<int64_t>>(0));
    ArvBuffer* b = arv_buffer_new_full(payload, nullptr, s->done_utime_.back().get(), nullptr);
    size_t n = 0;
    std::memset(const_cast<void*>(arv_buffer_get_data(b, &n)), 0, n);
    arv_stream_push_buffer(s->stream_, b);
  }
  if (arv_camera_are_chunks_available(cam, nullptr)) s->chunk_parser_ = arv_camera_create_chunk_parser(cam);
  s->control_lost_handler_ = g_signal_connect(arv_camera_get_device(cam), "control-lost",
                                              G_CALLBACK(&AravisSession::onControlLost), s.get());
  arv_camera_start_acquisition(cam, &err);
  check(err, "starting the acquisition");
  s->acquiring_ = true;
  return s;
}

void AravisSession::onControlLost(void*, void* self) {
  static_cast<AravisSession*>(self)->control_lost_.store(true);
}

AravisSession::~AravisSession() {
  if (camera_ && control_lost_handler_)
    g_signal_handler_disconnect(arv_camera_get_device(camera_), control_lost_handler_);
  if (camera_ && acquiring_ && !control_lost_.load() && !dead_.load()) {
    GError* err = nullptr;
    arv_camera_stop_acquisition(camera_, &err);
    g_clear_error(&err);
  }
  if (stream_) g_object_unref(stream_);  // joins the stream thread, frees the buffers
  if (chunk_parser_) g_object_unref(chunk_parser_);
  if (camera_) g_object_unref(camera_);
}

ArvBuffer* AravisSession::pop(int64_t timeout_us) {
  return arv_stream_timeout_pop_buffer(stream_, static_cast<guint64>(timeout_us > 0 ? timeout_us : 0));
}

void AravisSession::push(ArvBuffer* b) { arv_stream_push_buffer(stream_, b); }

int64_t AravisSession::takeDoneUtime(ArvBuffer* b) {
  auto* done = static_cast<std::atomic<int64_t>*>(const_cast<void*>(arv_buffer_get_user_data(b)));
  return done ? done->exchange(0, std::memory_order_acquire) : 0;
}

bool AravisSession::probe(std::string* why) {
  GError* err = nullptr;
  arv_camera_get_pixel_format(camera_, &err);
  if (!err) return true;
  if (why) *why = take(err);
  g_clear_error(&err);
  return false;
}

bool AravisSession::softwareTrigger(std::string* why) {
  GError* err = nullptr;
  arv_camera_software_trigger(camera_, &err);
  if (!err) return true;
  if (why) *why = take(err);
  g_clear_error(&err);
  return false;
}

void AravisSession::gvPacketStats(uint64_t* resent, uint64_t* missing) const {
  guint64 r = 0, m = 0;
  if (stream_ && ARV_IS_GV_STREAM(stream_)) arv_gv_stream_get_statistics(ARV_GV_STREAM(stream_), &r, &m);
  if (resent) *resent = r;
  if (missing) *missing = m;
}

}  // namespace stickies::capture
