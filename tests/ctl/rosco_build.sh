#!/bin/bash
# rosco_build.sh BUILD_DIR: build ROSCO's controller library from the source tree named by
# OWT_ROSCO_DIR (never copied into this repository) into BUILD_DIR/rosco, once (a lock keeps
# parallel tests from building it twice), and print the library's path. Exit 77 with the
# reason when OWT_ROSCO_DIR is unset or incomplete or gfortran is missing; 1 when the build
# fails (its log's end printed).
set -u
B=$1
R=${OWT_ROSCO_DIR:-}
if [ -z "$R" ]; then
  echo "SKIP: OWT_ROSCO_DIR is not set (a ROSCO 2.10.1 source tree with the IEA-22 DISCON.IN)" >&2
  exit 77
fi
if [ ! -f "$R/rosco/controller/CMakeLists.txt" ]; then
  echo "SKIP: OWT_ROSCO_DIR=$R has no rosco/controller/CMakeLists.txt" >&2
  exit 77
fi
if ! command -v gfortran > /dev/null; then
  echo "SKIP: gfortran is not installed (needed to build ROSCO)" >&2
  exit 77
fi
out=$B/rosco
exec 9> "$out.lock"
flock 9 # one build per guest; tests in two guests (ctest -j) do not see each other's lock
if [ ! -f "$out/libdiscon.so" ]; then
  # so each builds in its own folder and renames it into place: the first wins, the other's
  # copy is dropped (a rename onto a folder that holds files fails)
  tmp=$(mktemp -d "$B/rosco.build.XXXXXX")
  if ! { cmake -S "$R/rosco/controller" -B "$tmp" -DCMAKE_BUILD_TYPE=Release &&
         cmake --build "$tmp" -j2; } > "$tmp.log" 2>&1; then
    tail -n 20 "$tmp.log" >&2
    echo "FAIL: building ROSCO from $R (log $tmp.log)" >&2
    rm -rf "$tmp"
    exit 1
  fi
  rm -f "$tmp.log"
  [ -d "$out" ] && rmdir "$out" 2> /dev/null
  mv -T "$tmp" "$out" 2> /dev/null || rm -rf "$tmp"
  if [ ! -f "$out/libdiscon.so" ]; then
    echo "FAIL: no $out/libdiscon.so after building ROSCO" >&2
    exit 1
  fi
fi
echo "$out/libdiscon.so"
