// The Due glue: SAM core peripherals (SerialUSB, Serial1, TC1 channel 0, PWM, PIO) around
// the hardware-independent rumbo::Device. Only rumbo_due.ino uses it.
#pragma once

namespace dueBoard {
void begin();
void loop();
}  // namespace dueBoard
