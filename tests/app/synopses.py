#!/usr/bin/env python3
"""synopses.py OWT_HIL OWT_CTL SRC: every option a synopsis in docs/*.md or README.md shows
for an owt-hil subcommand (or owt-ctl) is one that command's --help knows (issue 19: docs
and --help drifted apart). A synopsis is a line of a code block (indented by 4 or fenced)
that starts with `owt-hil CMD` or `owt-ctl`, with its continuation lines (more indented,
starting with `[` or `-`)."""
import os
import re
import subprocess
import sys

OWT, CTL, SRC = sys.argv[1], sys.argv[2], sys.argv[3]
helps = {}


def help_of(cmd):
    if cmd not in helps:
        argv = [CTL, "--help"] if cmd == "owt-ctl" else [OWT, *cmd.split()[1:], "--help"]
        p = subprocess.run(argv, capture_output=True, text=True, cwd=SRC)
        helps[cmd] = p.stdout + p.stderr
    return helps[cmd]


files = [os.path.join(SRC, "README.md")] + sorted(
    os.path.join(SRC, "docs", f) for f in os.listdir(os.path.join(SRC, "docs")) if f.endswith(".md"))
fails = checked = 0
for path in files:
    lines = open(path, encoding="utf-8").read().split("\n")
    fenced = False
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.strip().startswith("```"):
            fenced = not fenced
            i += 1
            continue
        code = fenced or line.startswith("    ")
        m = re.match(r"\s*(owt-hil(?: dbc)? [a-z-]+|owt-ctl)\b(.*)", line) if code else None
        if not m or m.group(1).endswith("help"):
            i += 1
            continue
        cmd, text = m.group(1), m.group(2)
        if cmd.startswith("owt-hil dbc") and not re.match(r"owt-hil dbc (show|decode|encode)$", cmd):
            cmd = "owt-hil dbc"
        j = i + 1
        while j < len(lines) and re.match(r"\s{6,}[\[\-]", lines[j]) and (fenced or lines[j].startswith("    ")):
            text += " " + lines[j]
            j += 1
        h = help_of(cmd)
        if "usage" not in h.lower():
            i = j
            continue
        for opt in sorted(set(re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*|-[a-zA-Z])\b", text))):
            checked += 1
            if opt not in h:
                fails += 1
                print("FAIL: %s:%d: `%s` shows %s, which `%s --help` does not know"
                      % (os.path.relpath(path, SRC), i + 1, cmd, opt, cmd))
        i = j
print("%d options of the docs' synopses checked against --help, %d unknown" % (checked, fails))
sys.exit(1 if fails or not checked else 0)
