#!/bin/sh
# Every plot kind trike draws, rendered and checked as a reader sees it (tests/plot/
# render_check.py: no text on another text or cut by the page, each requested curve in its
# own colour). Usage: run_checks.sh TRIKE EXAMPLES_DIR. Exit 77 (ctest: skipped) without
# rsvg-convert or numpy, which scripts/quickstart installs.
set -u
trike=$1
ex=$2
here=$(dirname "$0")
py=/usr/bin/python3
command -v rsvg-convert >/dev/null 2>&1 || { echo "rsvg-convert missing (librsvg2-bin): skipped"; exit 77; }
$py -c 'import numpy' 2>/dev/null || { echo "numpy missing (python3-numpy): skipped"; exit 77; }
dir=$(mktemp -d /tmp/trike-plots-XXXXXX)
trap 'rm -rf "$dir"' EXIT
fail=0
# name, curves expected in distinct colours, then the trike arguments
check() {
  name=$1 curves=$2
  shift 2
  if ! "$trike" "$@" --plot "$dir/$name.svg" -q >/dev/null 2>"$dir/$name.err"; then
    echo "$name: trike $*: $(cat "$dir/$name.err")"
    fail=1
    return
  fi
  if ! $py "$here/render_check.py" --curves "$curves" "$dir/$name.svg"; then
    echo "$name: trike $* --plot $name.svg"
    fail=1
  fi
}
check sweep 9 sweep --speeds 1:20:39
check sweep-bicycle 3 sweep "$ex/bicycle-benchmark.yaml" --speeds 0:10:101
check sweep-flexible 9 sweep "$ex/auto-rickshaw-flexible.yaml" --speeds 1:12:23
check bode 1 bode --input T_steer --output yaw_rate
check bode-8-speeds 8 bode --input T_steer --output yaw_rate --speed 5:15:8
check bode-margins-at-0 1 bode --input road_front --output body_acc
check nyquist 1 margins --input road_front --output body_acc
check nyquist-loop 1 margins --loop T_steer:steer:300
check nyquist-speeds 3 margins --input T_steer --output yaw_rate --speed 5,10,15
check pole-map 0 modes --speed 5,10,15
check pzmap 0 tf --input T_steer --output yaw_rate
check pzmap-on-axis 0 tf "$ex/../tests/data/undamped-oscillator.yaml"
check sim-all-outputs 15 sim --input T_steer
check sim-two 2 sim --input T_steer --output roll,steer
check ride 3 ride --road iso8608:C --speed 40km/h --t 10
check vary-1 0 sweep --speeds 1:20:5 --vary steering.trail=0.03:0.1:4
check vary-2 0 sweep --speeds 1:20:5 --vary steering.trail=0.03:0.1:4 --vary steering.damping=0:20:3
check boundary-bicycle 3 boundary "$ex/bicycle-benchmark.yaml" --param K.2.1.2=55:110 --speed 0.5:12
check boundary-oscillators 2 boundary "$ex/../tests/data/two-oscillators.yaml" --param C.0.1.1=-45:10 --speed 0.5:12
check boundary-two 1 boundary "$ex/../tests/data/two-oscillators.yaml" --param C.0.1.1=0:100 --param C.1.1.1=-20:-2 --speed 0.5:8
check vary-flexible 0 sweep "$ex/auto-rickshaw-flexible.yaml" --speeds 2:10:9 --vary steering.bending.stiffness=8000:20000:4
$py "$here/render_check.py" --self-test >/dev/null || { echo "render_check.py --self-test failed"; fail=1; }
[ $fail -eq 0 ] && echo "every plot kind rendered and checked"
exit $fail
