#!/bin/bash
# vcan_icd.sh BUILD_DIR: the independent controller of tests/bus/icd_controller.py (written
# from docs/icd.md and the DBC only), run with the interpreter that has python-can.
cd "${OWT_SOURCE_DIR:-$(dirname "$0")/../..}"
for py in /usr/bin/python3 python3; do
  if "$py" -c "import can.interface" 2>/dev/null; then
    exec "$py" tests/bus/icd_controller.py "$1"
  fi
done
echo "vcan_icd: no python3 with python-can (apt-get install python3-can)" >&2
exit 77
