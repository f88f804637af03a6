// rumbo_due pin map (Arduino Due). Wiring: docs/hardware.md (thesis figs. 15–17).
#pragma once

// LDS (Xiaomi/Roborock LDS02RR, XV-11 protocol): its TX → RX1 (pin 19, Serial1), 115200 8N1.
// The Due's UARTs are 3.3 V, as is the LDS's TX: no level shifter.
#define PIN_LDS_RX 19
// LDS motor: PWM → gate of a logic-level N-MOSFET (low side), flyback diode across the motor.
// Pins 6–9 are PWM-controller channels, so analogWrite on them does not disturb the
// timer counter used for the steps.
#define PIN_LDS_PWM 7

// DRV8825 left wheel.
#define PIN_LEFT_STEP 22
#define PIN_LEFT_DIR 23
// DRV8825 right wheel.
#define PIN_RIGHT_STEP 24
#define PIN_RIGHT_DIR 25
// Both drivers: ENABLE (active low), and the microstep MODE pins (M0, M1, M2), shared.
#define PIN_DRV_ENABLE 26
#define PIN_DRV_M0 27
#define PIN_DRV_M1 28
#define PIN_DRV_M2 29
// 1/16 microstepping: M0 = 0, M1 = 0, M2 = 1 (DRV8825 datasheet table 1).
#define DRV_M0_LEVEL LOW
#define DRV_M1_LEVEL LOW
#define DRV_M2_LEVEL HIGH

// The right motor is mounted mirrored: its DIR is inverted so "forward" is positive on both.
#define LEFT_DIR_INVERT false
#define RIGHT_DIR_INVERT true
