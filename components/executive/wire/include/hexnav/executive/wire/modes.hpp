#pragma once

// The executive's modes and reasons <-> their IDL enums (idl/exec_mode.idl, hold_reason.idl,
// replan_reason.idl). Out-of-range wire values map to nullopt: the caller rejects the sample.

#include <optional>

#include "exec_mode.h"
#include "hold_reason.h"
#include "replan_reason.h"
#include "hexnav/executive/executive.hpp"

namespace hexnav::executive::adapter {

hexnav_msg_ExecMode to_msg(Mode m);
std::optional<Mode> from_msg(hexnav_msg_ExecMode m);

hexnav_msg_HoldReason to_msg(Reason r);
std::optional<Reason> from_msg(hexnav_msg_HoldReason r);

// Only the three replan reasons exist on the wire; other reasons are not replan reasons (nullopt).
std::optional<hexnav_msg_ReplanReason> to_replan_msg(Reason r);
std::optional<Reason> from_msg(hexnav_msg_ReplanReason r);

}  // namespace hexnav::executive::adapter
