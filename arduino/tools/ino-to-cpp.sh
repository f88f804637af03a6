#!/bin/sh
# Turns a sketch's .ino into the C++ the Arduino IDE (arduino-builder / arduino-cli) compiles:
# `#include <Arduino.h>` first, then a prototype for each top-level function the .ino
# defines, placed before its first function definition, with #line directives so errors name
# the .ino's own lines. The IDE finds the functions with ctags; this finds definitions that
# start in column 0 (`type name(args) {`), which is how rumbo_due.ino is written (its glue
# lives in due_board.cpp, which the IDE compiles untouched).
# Usage: tools/ino-to-cpp.sh path/to/sketch.ino > sketch.ino.cpp
set -eu
ino=$1
name=$(basename "$ino")
awk -v name="$name" '
  { line[NR] = $0 }
  /^[A-Za-z_][A-Za-z0-9_:<>*& ]*[ *&]+[A-Za-z_][A-Za-z0-9_]*[ ]*\([^;]*\)[ ]*(const[ ]*)?\{/ {
    if (!first) first = NR
    proto = $0
    sub(/[ ]*\{.*$/, "", proto)
    protos[++np] = proto
    at[np] = NR
  }
  END {
    print "#include <Arduino.h>"
    printf "#line 1 \"%s\"\n", name
    for (i = 1; i <= NR; i++) {
      if (i == first && np > 0) {
        for (k = 1; k <= np; k++) { printf "#line %d \"%s\"\n", at[k], name; print protos[k] ";" }
        printf "#line %d \"%s\"\n", i, name
      }
      print line[i]
    }
  }' "$ino"
