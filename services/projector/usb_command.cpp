#include "usb_command.h"

namespace stickies::projector {

device::BoardCommand toBoardCommand(const projector_cmd_t& cmd, uint32_t link_seq) {
  device::BoardCommand b;
  b.link_seq = link_seq;
  b.mode = static_cast<device::BoardMode>(static_cast<uint8_t>(cmd.mode));
  b.frame_seq = cmd.seq;
  b.request_id = cmd.request_id;
  if (cmd.mode == projector_cmd_t::MODE_TRACK) {
    if (cmd.content_hidden) b.flags = device::kFlagContentHidden;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) b.content_h[3 * r + c] = static_cast<float>(cmd.content_h[r][c]);
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 2; ++k) b.fiducial_corners[2 * i + k] = static_cast<float>(cmd.fiducial_corners[i][k]);
  } else if (cmd.mode == projector_cmd_t::MODE_INIT) {
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 2; ++k) b.init_rect[2 * i + k] = static_cast<float>(cmd.init_rect[i][k]);
  }
  return b;
}

projector_cmd_t fromBoardCommand(const device::BoardCommand& b) {
  projector_cmd_t c{};
  c.seq = b.frame_seq;
  c.mode = static_cast<int8_t>(b.mode);
  c.request_id = b.request_id;
  c.content_hidden = (b.flags & device::kFlagContentHidden) != 0;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.content_h[r][k] = b.content_h[3 * r + k];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 2; ++k) {
      c.fiducial_corners[i][k] = b.fiducial_corners[2 * i + k];
      c.init_rect[i][k] = b.init_rect[2 * i + k];
    }
  return c;
}

}  // namespace stickies::projector
