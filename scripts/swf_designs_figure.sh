#!/usr/bin/env bash
# docs/swf-designs.png: every smoother design of docs/swf.md (sessions 9-12) against the EKF on the
# eight paired 80 s trials of the design screen, ATE against CPU. Each design is written in terms
# of today's defaults (session 12: the design named default); fixed-lag is
# SwfOptions::FixedLagOdometry(), the default before. ~20 designs x 8 trials x up to 45 s of CPU:
# ~1.5 h with --jobs 2; runs already in the folder are reused.
# usage: scripts/swf_designs_figure.sh OUT_DIR [--viomc PATH] [--jobs N]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:?usage: scripts/swf_designs_figure.sh OUT_DIR [--viomc PATH] [--jobs N]}
shift
/usr/bin/python3 "$root/scripts/swf_designs.py" --out "$out" --trial-set screen "$@" \
  --design fixed-lag=swf.min-keyframe-parallax-px=10,swf.landmarks-in-prior=false,swf.first-estimate-landmarks=true,swf.transport-null-space=false,swf.min-parallax-deg=1,swf.loss-scale=2,swf.gate-frames-to-end-track=1 \
  --design kf0mp3fejl=swf.transport-null-space=false,swf.loss-scale=2,swf.gate-frames-to-end-track=1 \
  --design kf0mp3=swf.first-estimate-landmarks=true,swf.transport-null-space=false,swf.loss-scale=2,swf.gate-frames-to-end-track=1 \
  --design kf0mp3noloss=swf.first-estimate-landmarks=true,swf.transport-null-space=false,swf.loss-scale=2,swf.gate-frames-to-end-track=1,swf.loss=none \
  --design kf0mp3lm60=swf.first-estimate-landmarks=true,swf.transport-null-space=false,swf.loss-scale=2,swf.gate-frames-to-end-track=1,swf.max-landmarks=60 \
  --design kf0mp5=swf.first-estimate-landmarks=true,swf.transport-null-space=false,swf.min-parallax-deg=5,swf.loss-scale=2,swf.gate-frames-to-end-track=1 \
  --design kf0mp3w15=swf.first-estimate-landmarks=true,swf.transport-null-space=false,swf.loss-scale=2,swf.gate-frames-to-end-track=1,swf.window-size=15 \
  --design kf0mp3w20=swf.first-estimate-landmarks=true,swf.transport-null-space=false,swf.loss-scale=2,swf.gate-frames-to-end-track=1,swf.window-size=20 \
  --design kf0mp3tr=swf.loss-scale=2,swf.gate-frames-to-end-track=1 \
  --design kf0mp2tr=swf.min-parallax-deg=2,swf.loss-scale=2,swf.gate-frames-to-end-track=1 \
  --design kf0mp3trlm60=swf.loss-scale=2,swf.gate-frames-to-end-track=1,swf.max-landmarks=60 \
  --design kf0mp3trlm150=swf.loss-scale=2,swf.gate-frames-to-end-track=1,swf.max-landmarks=150 \
  --design kf0mp3trw20=swf.loss-scale=2,swf.gate-frames-to-end-track=1,swf.window-size=20 \
  --design trg0=swf.loss-scale=2,swf.gate-frames-to-end-track=0 \
  --design trg2=swf.loss-scale=2 \
  --design trg2ls3=swf.loss-scale=3 \
  --design default=swf.window-size=10 \
  --design trg2lm60=swf.loss-scale=2,swf.max-landmarks=60
