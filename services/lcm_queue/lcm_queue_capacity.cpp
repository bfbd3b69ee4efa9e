// libstickies-lcm-queue.so: loaded with LD_PRELOAD into a program that uses
// liblcm (lcm-logger, lcm-logplayer's subscribers, any LCM tool), it gives
// every lcm_subscribe() a deeper receive queue.
//
// Why: LCM 1.3 queues at most 30 received messages per subscription between
// its receive thread and the thread that calls lcm_handle(); the 31st is
// dropped in user space, silently (no kernel UDP drop, no counter).
// lcm-logger never raises that limit. The loop publishes ~2800 messages a
// second on its control URL, so a logger whose main thread is not scheduled
// for ~11 ms loses records: on two cores beside two busy processes, 1051 of
// 24000 messages at 2400 Hz (docs/lcm-tools.md, "A complete log").
//
// STICKIES_LCM_QUEUE_CAPACITY: the capacity (messages per subscription;
// 0 or negative = unbounded); unset or unparsable: kDefaultCapacity.
#include <dlfcn.h>
#include <lcm/lcm.h>

#include <cstdlib>

namespace {

// ~20 s of the loop's control traffic: a logger starved that long has worse
// problems; bounded so that a stuck subscriber cannot take all memory.
constexpr int kDefaultCapacity = 65536;

int capacity() {
  const char* e = std::getenv("STICKIES_LCM_QUEUE_CAPACITY");
  if (!e || !*e) return kDefaultCapacity;
  char* end = nullptr;
  const long v = std::strtol(e, &end, 10);
  if (*end != '\0' || v > 1 << 30) return kDefaultCapacity;
  return static_cast<int>(v);
}

using SubscribeFn = lcm_subscription_t* (*)(lcm_t*, const char*, lcm_msg_handler_t, void*);

}  // namespace

extern "C" __attribute__((visibility("default"))) lcm_subscription_t* lcm_subscribe(lcm_t* lcm, const char* channel,
                                                                                    lcm_msg_handler_t handler,
                                                                                    void* userdata) {
  static const SubscribeFn real = reinterpret_cast<SubscribeFn>(dlsym(RTLD_NEXT, "lcm_subscribe"));
  if (!real) return nullptr;  // no liblcm behind us: nothing to subscribe with
  lcm_subscription_t* sub = real(lcm, channel, handler, userdata);
  if (sub) lcm_subscription_set_queue_capacity(sub, capacity());
  return sub;
}
