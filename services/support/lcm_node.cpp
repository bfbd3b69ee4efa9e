#include "support/lcm_node.h"

#include <unistd.h>

#include <stdexcept>

namespace stickies::svc {

LcmUrls parseLcmUrls(const Config& root) {
  LcmUrls u;
  const Config s = root.sectionOr("lcm");
  u.control = s.get<std::string>("url", u.control);
  u.bulk = s.get<std::string>("bulk_url", u.bulk);
  if (u.control.empty()) throw ConfigError(s.where("url") + ": empty LCM URL");
  if (u.bulk.empty()) throw ConfigError(s.where("bulk_url") + ": empty LCM URL");
  if (!s.get<bool>("multi_host", false)) {
    for (const auto& [key, url] : {std::pair<const char*, const std::string*>{"url", &u.control}, {"bulk_url", &u.bulk}})
      if (lcmUrlTtl(*url) > 0)
        throw ConfigError(s.where(key) + ": ttl=" + std::to_string(lcmUrlTtl(*url)) +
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

LcmEndpoint::LcmEndpoint(const std::string& url) : url_(url), lcm_(url) {
  if (!lcm_.good()) throw std::runtime_error("cannot open LCM at '" + url + "'");
  buffer_.resize(4096);
  if (!PublishCounts::processDir().empty())
    counts_ = std::make_unique<PublishCounts>(PublishCounts::processDir(), PublishCounts::processService(), url);
}

namespace {
double g_default_heartbeat_period_s = 0.5;
}

void Heartbeat::setDefaultPeriod(double period_s) { g_default_heartbeat_period_s = period_s; }

Heartbeat::Heartbeat(LcmEndpoint& lcm, std::string channel, std::string service, double period_s)
    : lcm_(lcm),
      channel_(std::move(channel)),
      period_us_(static_cast<int64_t>((period_s < 0 ? g_default_heartbeat_period_s : period_s) * 1e6)) {
  msg_.service = std::move(service);
  msg_.pid = static_cast<int32_t>(getpid());
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  msg_.host = host;
  msg_.progress = 0;
  msg_.last_seq = -1;
  msg_.state = heartbeat_t::STARTING;
}

void Heartbeat::tick(int64_t progress, int64_t last_seq, int8_t state) {
  const int64_t now = monoUs();
  if (now < next_us_ && state == msg_.state) return;
  next_us_ = now + period_us_;
  msg_.utime = nowUtime();
  msg_.progress = progress;
  msg_.last_seq = last_seq;
  msg_.state = state;
  lcm_.publish(channel_, msg_);
}

}  // namespace stickies::svc
