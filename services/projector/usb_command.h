#pragma once
// projector_cmd_t <-> the board's command (device/projector_protocol.h).
// Only the fields the mode uses are copied (float32, projector px); the
// others go out as zeros, as the protocol requires, so a HOLD that stands
// in for a rejected command never carries its NaNs to the board.
#include <cstdint>

#include "device/projector_protocol.h"
#include "stickies/projector_cmd_t.hpp"

namespace stickies::projector {

static_assert(projector_cmd_t::MODE_TRACK == static_cast<int>(device::BoardMode::kTrack) &&
              projector_cmd_t::MODE_INIT == static_cast<int>(device::BoardMode::kInit) &&
              projector_cmd_t::MODE_BLANK == static_cast<int>(device::BoardMode::kBlank) &&
              projector_cmd_t::MODE_HOLD == static_cast<int>(device::BoardMode::kHold) &&
              projector_cmd_t::MODE_TEST == static_cast<int>(device::BoardMode::kTest));

/// link_seq is the connection's counter (+1 per command sent). The result
/// may still fail device::validate (mode out of range, NaN, too far out).
device::BoardCommand toBoardCommand(const projector_cmd_t& cmd, uint32_t link_seq);

/// What a board received, as the projector command it stands for (seq,
/// mode, request id, content hidden, the fields the mode uses; the rest
/// zero): the twin's board hands it to the virtual rig's projector.
projector_cmd_t fromBoardCommand(const device::BoardCommand& b);

}  // namespace stickies::projector
