#pragma once
// Who made a projector command, by the convention of its seq
// (projector_cmd_t.seq, the device protocol's frame_seq):
//   seq >= 0   the loop: the camera frame the command descends from;
//   kStartupSeq  the projector's start-up state, repeated until its first command;
//   kLocalSeq  the projector's or the device's own command (a watchdog
//              blank, a hidden content, a mode request). The device protocol
//              refuses anything lower; the rig takes it as local too.
// Only loop commands take part in the lock-step gate and the late-command
// rule; the others take effect by their origin (the rig: rig/command_intake.h).
#include <cstdint>

namespace stickies::device {

enum class CommandOrigin : uint8_t { kLoop, kStartup, kLocal };

inline constexpr int64_t kStartupSeq = -1;  ///< also rig::ShownState::cmd_seq before any command
inline constexpr int64_t kLocalSeq = -2;

constexpr CommandOrigin commandOrigin(int64_t seq) {
  if (seq >= 0) return CommandOrigin::kLoop;
  return seq == kStartupSeq ? CommandOrigin::kStartup : CommandOrigin::kLocal;
}
constexpr bool isLoopCommand(int64_t seq) { return commandOrigin(seq) == CommandOrigin::kLoop; }

}  // namespace stickies::device
