#!/bin/sh
# cli.sh OWT_HIL OWT_CTL SRC: command-line conventions (issue 19): every subcommand answers
# --help with its usage on stdout and exit 0, `help CMD` prints the same, `--version` of both
# programs prints the project(VERSION) of CMakeLists.txt, an unknown command exits 2.
H=$1 C=$2 SRC=$3
pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
want=$(sed -n 's/^project(owt_hil VERSION \([0-9.]*\).*/\1/p' "$SRC/CMakeLists.txt")
[ "$("$H" --version)" = "owt-hil $want" ] && ok || bad "owt-hil --version: $("$H" --version) (want $want)"
[ "$("$H" version)" = "owt-hil $want" ] && ok || bad "owt-hil version"
[ "$("$C" --version)" = "owt-ctl $want" ] && ok || bad "owt-ctl --version: $("$C" --version 2>&1)"
cmds=$("$H" help | awk '/^  [a-z]/ {print $1}')
[ -n "$cmds" ] && ok || bad "owt-hil help lists no command"
for c in $cmds; do
  a=$("$H" "$c" --help 2>/dev/null); rc=$?
  [ $rc -eq 0 ] && ok || bad "$c --help exits $rc"
  [ "$c" = version ] || { echo "$a" | grep -q "usage: owt-hil $c" && ok || bad "$c --help: no usage line"; }
  b=$("$H" help "$c" 2>/dev/null)
  [ "$a" = "$b" ] && ok || bad "help $c differs from $c --help"
done
"$H" dbc show --help | grep -q "usage: owt-hil dbc show" && ok || bad "dbc show --help"
"$H" frobnicate >/dev/null 2>&1; [ $? -eq 2 ] && ok || bad "unknown command exit"
"$H" help frobnicate >/dev/null 2>&1; [ $? -eq 2 ] && ok || bad "help of an unknown command"
# owt-ctl --csv never writes through a symbolic link nor replaces a file without --force
t=$(mktemp -d)
echo keep > "$t/target"; ln -s "$t/target" "$t/link.csv"; echo old > "$t/old.csv"
"$C" --bus vcan0 --csv "$t/link.csv" --steps 1 >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && [ "$(cat "$t/target")" = keep ] && ok || bad "owt-ctl --csv through a link: rc $rc"
"$C" --bus vcan0 --csv "$t/old.csv" --steps 1 2>"$t/err" >/dev/null; rc=$?
[ $rc -eq 2 ] && [ "$(cat "$t/old.csv")" = old ] && grep -q -- --force "$t/err" && ok || bad "owt-ctl --csv over a file: rc $rc"
rm -rf "$t"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
