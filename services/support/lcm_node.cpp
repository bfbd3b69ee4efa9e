#include "support/lcm_node.h"

#include "support/service_main.h"
#include "support/standby.h"

#include <fcntl.h>
#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include <stdexcept>

#include "util/alloc_counter.h"
#include "util/run_instance.h"

namespace stickies::support {

LcmUrls parseLcmUrls(const Config& root) { return parseLcmUrls(root, std::getenv("LCM_DEFAULT_URL")); }

LcmUrls parseLcmUrls(const Config& root, const char* lcm_default_url) {
  LcmUrls u;
  const Config s = root.sectionOr("lcm");
  const bool from_env = !s.has("url") && lcm_default_url && *lcm_default_url;
  u.control = from_env ? std::string(lcm_default_url) : s.get<std::string>("url", u.control);
  u.bulk = s.get<std::string>("bulk_url", u.bulk);
  u.local_bus = s.get<std::string>("local_bus", u.local_bus);
  if (u.local_bus != "auto" && u.local_bus != "off" && (u.local_bus.empty() || u.local_bus[0] != '/'))
    throw ConfigError(s.where("local_bus") + ": expected auto, off or an absolute directory, got '" + u.local_bus + "'");
  if (u.control.empty()) throw ConfigError(s.where("url") + ": empty LCM URL");
  if (u.bulk.empty()) throw ConfigError(s.where("bulk_url") + ": empty LCM URL");
  for (const Config& g : s.has("groups") ? s.list("groups") : std::vector<Config>{}) {
    g.rejectUnknown({"port_offset", "channels"});
    LcmGroup group;
    const int offset = g.get<int>("port_offset");
    if (offset == 0) throw ConfigError(g.where("port_offset") + ": 0 is the control URL's own port");
    try {
      group.url = shiftedPortUrl(u.control, offset);
    } catch (const std::exception& e) {
      throw ConfigError(g.where("port_offset") + ": " + e.what());
    }
    group.channels = g.get<std::vector<std::string>>("channels");
    if (group.channels.empty()) throw ConfigError(g.where("channels") + ": empty list");
    for (const std::string& c : group.channels)
      for (const LcmGroup& other : u.groups)
        for (const std::string& o : other.channels)
          if (o == c) throw ConfigError(g.where("channels") + ": " + c + " is in two groups");
    for (const LcmGroup& other : u.groups)
      if (other.url == group.url) throw ConfigError(g.where("port_offset") + ": two groups on " + group.url);
    u.groups.push_back(std::move(group));
    if (u.groups.size() > kMaxLcmGroups)
      throw ConfigError(s.where("groups") + ": more than " + std::to_string(kMaxLcmGroups) + " groups");
  }
  if (!s.get<bool>("multi_host", false)) {
    for (const auto& [key, url] : {std::pair<const char*, const std::string*>{"url", &u.control}, {"bulk_url", &u.bulk}})
      if (lcmUrlTtl(*url) > 0)
        throw ConfigError((from_env && std::string(key) == "url" ? "LCM_DEFAULT_URL (lcm.url unset)" : s.where(key)) +
                          ": ttl=" + std::to_string(lcmUrlTtl(*url)) +
                          " sends the loop's messages to other machines, and LCM has no authentication (anyone on "
                          "the group can command the projector); set lcm.multi_host: true to allow it "
                          "(configs/two_hosts.yaml, docs/reliability.md)");
  }
  return u;
}

int lcmUrlTtl(const std::string& url) {
  const size_t q = url.find('?');
  if (q == std::string::npos) return 0;
  size_t i = q + 1;
  while (i < url.size()) {
    size_t amp = url.find('&', i);
    if (amp == std::string::npos) amp = url.size();
    const std::string kv = url.substr(i, amp - i);
    if (kv.rfind("ttl=", 0) == 0) {
      try {
        return std::stoi(kv.substr(4));
      } catch (const std::exception&) {
        return 255;  // unreadable: assume the worst
      }
    }
    i = amp + 1;
  }
  return 0;
}

namespace {
std::string g_default_local_bus = "off";
std::string g_groups_control_url;
std::vector<LcmGroup> g_default_groups;
}  // namespace

void LcmEndpoint::setDefaultLocalBus(const std::string& mode) { g_default_local_bus = mode; }

void LcmEndpoint::setDefaultGroups(const std::string& control_url, const std::vector<LcmGroup>& groups) {
  g_groups_control_url = control_url;
  g_default_groups = groups;
}

std::string LcmEndpoint::localBusDir(const std::string& url, const std::string& mode) {
  if (mode == "off" || mode.empty()) return "";
  if (mode != "auto") return mode;
  // One bus per URL (group, port, options), so runs on other ports never
  // cross, as with LCM itself.
  const uint64_t h = transport::fnv1a64(reinterpret_cast<const uint8_t*>(url.data()), url.size());
  char name[64];
  std::snprintf(name, sizeof name, "/dev/shm/stickies-bus-%016llx", static_cast<unsigned long long>(h));
  return name;
}

namespace {
bool g_held = false;       ///< this process is a spare not yet promoted
bool g_stopped = false;    ///< ... that was stopped instead
std::string g_held_name;
}  // namespace

LcmEndpoint::LcmEndpoint(const std::string& url, const std::string& local_bus) : url_(url), lcm_(url) {
  if (!lcm_.good()) throw std::runtime_error("cannot open LCM at '" + url + "'");
  gated_ = g_held || g_stopped;  // a spare's endpoint waits at its first use
  buffer_.resize(4096);
  if (url == g_groups_control_url)
    for (const LcmGroup& g : g_default_groups) groups_.push_back({g.url, g.channels, nullptr, false});
  if (!PublishCounts::processDir().empty())
    counts_ = std::make_unique<PublishCounts>(PublishCounts::processDir(), PublishCounts::processService(), url);
  const std::string dir = localBusDir(url, local_bus.empty() ? g_default_local_bus : local_bus);
  if (!dir.empty()) {
    try {
      bus_ = std::make_unique<transport::LocalBus>(dir);
    } catch (const std::exception& e) {
      spdlog::warn("local bus off (LCM only): {}", e.what());
    }
  }
}

bool LcmEndpoint::publishBytes(const std::string& channel, const uint8_t* data, size_t n) {
  if (!passGate()) return false;
  // Local peers first: the LCM send delivers to every process on the URL
  // inside the syscall, and the local copy is the one the receiver uses.
  if (bus_) bus_->publish(channel, data, n);
  lcm::LCM* lcm = lcmFor(channel, false);
  if (!lcm || lcm->publish(channel, data, static_cast<unsigned>(n)) != 0) {
    spdlog::warn("LCM publish on {} failed", channel);
    return false;
  }
  if (counts_) counts_->count(channel);
  return true;
}

lcm::LCM* LcmEndpoint::lcmFor(const std::string& channel, bool subscribing) {
  for (Group& g : groups_) {
    bool member = false;
    for (const std::string& c : g.channels) member = member || c == channel;
    if (!member) continue;
    if (!g.lcm) {
      g.lcm = std::make_unique<lcm::LCM>(g.url);
      if (!g.lcm->good()) {
        spdlog::error("cannot open LCM at '{}' (lcm.groups, for {})", g.url, channel);
        g.lcm.reset();
        return nullptr;
      }
    }
    g.receiving = g.receiving || subscribing;
    return g.lcm.get();
  }
  return &lcm_;
}

int LcmEndpoint::pollFds(pollfd* out) {
  int k = 0;
  out[k++] = {lcm_.getFileno(), POLLIN, 0};
  for (const Group& g : groups_)
    if (g.receiving && g.lcm) out[k++] = {g.lcm->getFileno(), POLLIN, 0};
  if (bus_) out[k++] = {bus_->fd(), POLLIN, 0};
  return k;
}

int LcmEndpoint::drainLcm() {
  pollfd fds[kMaxPollFds];
  lcm::LCM* owners[kMaxPollFds];
  int k = 0;
  owners[k] = &lcm_;
  fds[k++] = {lcm_.getFileno(), POLLIN, 0};
  for (Group& g : groups_)
    if (g.receiving && g.lcm) {
      owners[k] = g.lcm.get();
      fds[k++] = {g.lcm->getFileno(), POLLIN, 0};
    }
  if (::poll(fds, static_cast<nfds_t>(k), 0) <= 0) return 0;
  int n = 0;
  for (int i = 0; i < k; ++i) {
    if (!(fds[i].revents & POLLIN)) continue;
    if (owners[i]->handle() != 0) return -1;
    ++n;
  }
  return n;
}

void LcmEndpoint::Raw::onMessage(const lcm_recv_buf_t* rb, const char*, void* user) {
  auto* self = static_cast<Raw*>(user);
  if (!self->firstCopy(rb->data, rb->data_size, transport::DuplicateFilter::kLcm)) return;
  self->deliver(static_cast<const uint8_t*>(rb->data), rb->data_size, rb->recv_utime);
}

void LcmEndpoint::subscribeBytes(const std::string& channel,
                                 std::function<void(const uint8_t*, size_t, int64_t)> handler) {
  auto sub = std::make_unique<Raw>();
  sub->handler = std::move(handler);
  sub->channel = channel;
  sub->on_lcm = &Raw::onMessage;
  addSubscription(std::move(sub));
}

void LcmEndpoint::holdUntilPromoted(const std::string& service) {
  g_held = true;
  g_held_name = service;
}

void LcmEndpoint::addSubscription(std::unique_ptr<Sub> sub) {
  if (g_held || g_stopped) {
    gated_ = true;  // made at the promotion (openGate)
  } else {
    attach(*sub);
  }
  subs_.push_back(std::move(sub));
}

void LcmEndpoint::attach(Sub& sub) {
  sub.attached = true;
  sub.dedup = bus_ && bus_->join(sub.channel);
  // A grouped channel is heard on the control URL too: a publisher that
  // does not know the groups (lcm-logplayer, a raw lcm::LCM, another
  // host's older config) still reaches it, and it costs nothing while
  // nobody publishes it there.
  lcm::LCM* group = lcmFor(sub.channel, true);
  for (lcm::LCM* lcm : {group, group == &lcm_ ? nullptr : &lcm_}) {
    if (!lcm) continue;  // logged; the channel's group cannot be opened
    deepenQueue(lcm_subscribe(lcm->getUnderlyingLCM(), sub.channel.c_str(), sub.on_lcm, &sub));
    // LCM opens its receive socket lazily, on the first handle(): until
    // then, messages sent to this process are lost. Open it now.
    (void)lcm->getFileno();
  }
}

bool LcmEndpoint::openGate() {
  if (g_held) {
    g_held = false;
    if (!awaitPromotion(g_held_name)) {
      g_stopped = true;
      requestStop();
    }
  }
  if (g_stopped) return false;
  gated_ = false;
  for (auto& sub : subs_)
    if (!sub->attached) attach(*sub);
  return true;
}

int LcmEndpoint::drainLocal() {
  int n = 0;
  transport::LocalBus::Datagram d;
  while (bus_->receive(d)) {
    const int64_t now = nowUtime();
    for (auto& sub : subs_) {
      if (sub->channel.size() != d.channel_len || sub->channel.compare(0, d.channel_len, d.channel, d.channel_len) != 0)
        continue;
      if (sub->firstCopy(d.data, d.size, transport::DuplicateFilter::kLocal)) sub->deliver(d.data, d.size, now);
    }
    ++n;
  }
  return n;
}

int LcmEndpoint::handle(int timeout_ms) {
  if (!passGate()) return 0;
  if (!bus_ && groups_.empty()) return lcm_.handleTimeout(timeout_ms);
  // Both paths every time: the LCM copies must not queue up behind a busy
  // local stream (the duplicate filter only remembers the last messages).
  if (const int n = drain()) return n;
  pollfd fds[kMaxPollFds];
  const int k = pollFds(fds);
  const int r = ::poll(fds, static_cast<nfds_t>(k), timeout_ms < 0 ? -1 : timeout_ms);
  if (r < 0) return errno == EINTR ? 0 : -1;
  return r == 0 ? 0 : drain();
}

int LcmEndpoint::drain() {
  if (!passGate()) return 0;
  int n = 0;
  for (;;) {
    const int local = bus_ ? drainLocal() : 0;
    const int lcm = drainLcm();
    if (lcm < 0) return n + local;
    if (local + lcm == 0) return n;
    n += local + lcm;
  }
}

int LcmEndpoint::wait(int64_t timeout_us) {
  if (!passGate()) return 0;
  if (const int n = drain()) return n;
  pollfd fds[kMaxPollFds];
  const int k = pollFds(fds);
  const int64_t t = timeout_us < 0 ? 0 : timeout_us;
  const timespec ts{static_cast<time_t>(t / 1000000), static_cast<long>((t % 1000000) * 1000)};
  if (::ppoll(fds, static_cast<nfds_t>(k), &ts, nullptr) <= 0) return 0;
  return drain();
}

uint64_t LcmEndpoint::duplicatesDropped() const {
  uint64_t n = 0;
  for (const auto& s : subs_) n += s->filter.dropped();
  return n;
}

namespace {
double g_default_heartbeat_period_s = 0.5;
}

void Heartbeat::setDefaultPeriod(double period_s) { g_default_heartbeat_period_s = period_s; }

std::string hostName() {
  char h[256] = {};
  gethostname(h, sizeof h - 1);
  return h;
}

Heartbeat::Heartbeat(LcmEndpoint& lcm, std::string channel, std::string service, double period_s)
    : lcm_(lcm),
      channel_(std::move(channel)),
      period_us_(static_cast<int64_t>((period_s < 0 ? g_default_heartbeat_period_s : period_s) * 1e6)) {
  msg_.service = std::move(service);
  msg_.pid = static_cast<int32_t>(getpid());
  msg_.host = hostName();
  msg_.progress = 0;
  msg_.last_seq = -1;
  msg_.state = heartbeat_t::STARTING;
  msg_.heap_allocs = -1;
  msg_.cpu_us = 0;
  msg_.rss_kb = -1;
  statm_fd_ = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  page_kb_ = sysconf(_SC_PAGESIZE) / 1024;
}

Heartbeat::~Heartbeat() {
  if (statm_fd_ >= 0) ::close(statm_fd_);
}

int32_t Heartbeat::residentKb() const {
  // pread into a stack buffer: no allocation, one syscall.
  if (statm_fd_ < 0) return -1;
  char buf[128];
  const ssize_t n = ::pread(statm_fd_, buf, sizeof buf - 1, 0);
  if (n <= 0) return -1;
  buf[n] = 0;
  char* p = buf;
  std::strtol(p, &p, 10);  // size
  const long resident = std::strtol(p, nullptr, 10);
  return static_cast<int32_t>(resident * page_kb_);
}

void Heartbeat::tick(int64_t progress, int64_t last_seq, int8_t state) {
  const int64_t now = monoUs();
  if (now < next_us_ && state == msg_.state) return;
  next_us_ = now + period_us_;
  msg_.utime = nowUtime();
  msg_.progress = progress;
  msg_.last_seq = last_seq;
  msg_.state = state;
  msg_.heap_allocs = heapAllocations();
  timespec cpu{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu);
  msg_.cpu_us = static_cast<int64_t>(cpu.tv_sec) * 1000000 + cpu.tv_nsec / 1000;
  msg_.rss_kb = residentKb();
  lcm_.publish(channel_, msg_);
}

}  // namespace stickies::support
