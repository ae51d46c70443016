/// The gate's rule for ending a track, shared by the EKF and the smoother
/// (gate_frames_to_end_track in EkfOptions and SwfOptions): a rejected measurement is always
/// left out, and the track ends once the gate has rejected it in that many consecutive frames
/// (0: never; 1: at its first rejection, XIVO's rule). A frame without a rejection resets the
/// count.
#pragma once

#include "core/option_table.h"

namespace viomc::estimators {

/// Counts this frame in *rejected_frames (the run of consecutive frames in which the gate
/// rejected the track) and returns true when the track ends now.
inline bool GateEndsTrack(bool rejected, int frames_to_end_track, int* rejected_frames) {
  *rejected_frames = rejected ? *rejected_frames + 1 : 0;
  return rejected && frames_to_end_track > 0 && *rejected_frames >= frames_to_end_track;
}

/// The row of gate-frames-to-end-track for an options struct with that int field.
template <class O>
core::Option<O> GateFramesToEndTrackOption() {
  return {"gate-frames-to-end-track", &O::gate_frames_to_end_track, core::InRange(0, 1000),
          "the gate ends a track after rejecting it in this many consecutive frames (0: never)"};
}

}  // namespace viomc::estimators
