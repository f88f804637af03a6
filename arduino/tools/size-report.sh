#!/bin/sh
# The sketch's size report: flash (text + initialised data, what bossac writes), static RAM
# (initialised + zeroed data) and what is left of the RAM for the stack, which grows down
# from the top of RAM towards the heap (flash.ld: _end to __StackTop). Fails when the stack
# is left less than MIN_STACK bytes.
# Usage: tools/size-report.sh file.elf FLASH_BYTES RAM_BYTES MIN_STACK
set -eu
elf=$1 flash=$2 ram=$3 min=$4
arm-none-eabi-size -A "$elf" | awk -v flash="$flash" -v ram="$ram" -v min="$min" -v elf="$(basename "$elf")" '
  $1 == ".text" { text = $2 }
  $1 == ".ARM.exidx" { exidx = $2 }
  $1 == ".relocate" { data = $2 }
  $1 == ".bss" { bss = $2 }
  END {
    f = text + exidx + data; r = data + bss; stack = ram - r
    printf "%s: flash %d of %d bytes (%.1f %%): .text %d, .ARM.exidx %d, .relocate (initialised data) %d\n", elf, f, flash, 100 * f / flash, text, exidx, data
    printf "%s: static RAM %d of %d bytes (%.1f %%): .relocate %d, .bss %d\n", elf, r, ram, 100 * r / ram, data, bss
    printf "%s: stack headroom %d bytes (RAM above the static data, shared with the heap), at least %d wanted\n", elf, stack, min
    if (text == 0) { print elf ": no .text section: not a sketch ELF" > "/dev/stderr"; exit 1 }
    if (f > flash) { print elf ": does not fit the flash" > "/dev/stderr"; exit 1 }
    if (stack < min) { print elf ": RAM over budget: less than " min " bytes left for the stack" > "/dev/stderr"; exit 1 }
  }'
