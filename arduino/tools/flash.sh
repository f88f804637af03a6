#!/bin/sh
# Flashes the sketch onto a Due through its native USB port without the IDE, as the IDE's
# upload does (boards.txt arduino_due_x: upload.use_1200bps_touch, wait_for_upload_port,
# native_usb; platform.txt tools.bossac.upload.pattern):
#   1. the 1200-baud touch: open the port at 1200 baud and close it. The sketch's USB CDC
#      code (CDC.cpp) sees DTR drop at 1200 baud, erases the flash and resets into the
#      SAM-BA bootloader, which comes back as a new USB serial port.
#   2. wait for that port (the same name, or a new /dev/ttyACM*),
#   3. bossac: erase, write, verify, boot from flash, reset.
# Debian's bossac is 1.9.1, whose -U and -b take an optional "=value": the long options
# below mean what the IDE's "-U true ... -b" means to its bossac 1.6.1.
# Usage: tools/flash.sh check PORT       the port checks alone (make runs them before building)
#        tools/flash.sh PORT file.bin     checks, touch, wait, bossac
# DRY_RUN=1: print the commands instead of running them (and skip the port's checks).
set -eu
say() { echo "make flash: $*" >&2; }
check() {
  if [ -z "$1" ]; then
    say "no PORT given: name the Due's native USB port, e.g. make -C arduino flash PORT=/dev/ttyACM0 (the native port's USB id is 2341:003e, shown as Arduino Due by lsusb; ls /dev/ttyACM*)"
    exit 2
  fi
  [ "${DRY_RUN:-}" = 1 ] && return 0
  if [ ! -e "$1" ]; then
    say "$1 does not exist: is the Due plugged in by its native USB port? (ls /dev/ttyACM*)"
    exit 2
  fi
  if [ ! -r "$1" ] || [ ! -w "$1" ]; then
    say "cannot open $1: add yourself to its group (ls -l $1; usually dialout) and log in again"
    exit 2
  fi
  command -v bossac >/dev/null 2>&1 || { say "bossac not found: apt-get install bossa-cli"; exit 2; }
}
if [ "${1:-}" = check ]; then
  check "${2:-}"
  exit 0
fi
port=${1:-}
bin=${2:-}
check "$port"
if [ ! -f "$bin" ]; then
  say "no firmware image at $bin (make -C arduino sketch builds it)"
  exit 2
fi
run() {
  if [ "${DRY_RUN:-}" = 1 ]; then echo "$*"; else "$@"; fi
}
before=$(ls /dev/ttyACM* 2>/dev/null | sort | tr '\n' ' ')
# stty opens the port, sets 1200 baud, and closes it; hupcl drops DTR on that close.
run stty -F "$port" 1200 hupcl
upload=$port
if [ "${DRY_RUN:-}" != 1 ]; then
  # The board drops off the bus and comes back as the bootloader within about a second.
  sleep 0.5
  i=0
  upload=
  while [ $i -lt 40 ]; do
    for p in /dev/ttyACM*; do
      [ -e "$p" ] || continue
      case " $before " in *" $p "*) [ "$p" = "$port" ] && upload=$p ;; *) upload=$p ;; esac
    done
    [ -n "$upload" ] && break
    sleep 0.25
    i=$((i + 1))
  done
  if [ -z "$upload" ]; then
    say "the bootloader's port did not appear within 10 s after the 1200-baud touch: press the Due's ERASE button for a second, then RESET, and try again"
    exit 1
  fi
  sleep 0.5
fi
run bossac --port="$upload" --usb-port=1 --erase --write --verify --boot=1 --reset "$bin"
