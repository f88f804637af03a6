// rumbo_due: the rumbo robot's Arduino Due firmware.
//
// Relays the LDS's XV-11 frames to the host over the native USB port (SerialUSB,
// 2341:003E) inside the rumbo link protocol (docs/link-protocol.md), drives two steppers
// through DRV8825s from a 40 kHz timer interrupt, runs the LDS motor's PI loop, and stops
// the wheels when the host goes quiet. The logic is in src/rumbo/ (no Arduino headers
// there, tested on the host and in the browser: make -C arduino test, make -C arduino
// wasm); due_board.cpp is the glue to the SAM core. This file stays this small on purpose:
// the IDE rewrites an .ino (adds prototypes before its first function), never a .cpp.
//
// NEVER open the native port at 1200 baud: opening and closing it at 1200 erases the
// board (the bootloader's "touch"). The host opens it at 115200; the baud rate is
// otherwise ignored on USB CDC.
#include "due_board.h"

void setup() { dueBoard::begin(); }

void loop() { dueBoard::loop(); }
