#!/bin/bash
# vcan_icd.sh BUILD_DIR: the independent controller of tests/bus/icd_controller.py (written
# from docs/icd.md and the DBC only), run with the interpreter that has python-can.
source "$(dirname "$0")/vcan_common.sh"
cd "${OWT_SOURCE_DIR:-$(dirname "$0")/../..}" # no temporary folder: exec ends the shell
py=$(python_can) || { echo "vcan_icd: no python3 with python-can (apt-get install python3-can)" >&2; exit 77; }
exec "$py" tests/bus/icd_controller.py "$1"
