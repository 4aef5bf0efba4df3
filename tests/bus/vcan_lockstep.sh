#!/bin/bash
# vcan_lockstep.sh BUILD_DIR: python-can lock-step client (tests/bus/vcan_lockstep.py), run
# with the interpreter that has python-can (Debian's python3-can lives in /usr/bin/python3's
# dist-packages; a python3 earlier in PATH, e.g. pyenv's, may not see it).
source "$(dirname "$0")/vcan_common.sh"
cd "${OWT_SOURCE_DIR:-$(dirname "$0")/../..}" # no temporary folder: exec ends the shell
py=$(python_can) || { echo "vcan_lockstep: no python3 with python-can (apt-get install python3-can)" >&2; exit 1; }
exec "$py" tests/bus/vcan_lockstep.py "$1"
