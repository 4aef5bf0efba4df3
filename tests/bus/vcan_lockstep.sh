#!/bin/bash
# vcan_lockstep.sh BUILD_DIR: python-can lock-step client (tests/bus/vcan_lockstep.py), run
# with the interpreter that has python-can (Debian's python3-can lives in /usr/bin/python3's
# dist-packages; a python3 earlier in PATH, e.g. pyenv's, may not see it).
cd "${OWT_SOURCE_DIR:-$(dirname "$0")/../..}"
for py in /usr/bin/python3 python3; do
  if "$py" -c "import can.interface" 2>/dev/null; then
    exec "$py" tests/bus/vcan_lockstep.py "$1"
  fi
done
echo "vcan_lockstep: no python3 with python-can (apt-get install python3-can)" >&2
exit 1
