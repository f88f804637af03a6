// rumbo_due: the rumbo robot's Arduino Due firmware.
//
// Relays the LDS's XV-11 frames to the host over the native USB port (SerialUSB,
// 2341:003E) inside the rumbo link protocol (docs/link-protocol.md), drives two steppers
// through DRV8825s from a 40 kHz timer interrupt, runs the LDS motor's PI loop, and stops
// the wheels when the host goes quiet. All of the logic is in src/rumbo/ (no Arduino
// headers there, tested on the host: make -C arduino test); this file is the glue.
//
// NEVER open the native port at 1200 baud: opening and closing it at 1200 erases the
// board (the bootloader's "touch"). The host opens it at 115200; the baud rate is
// otherwise ignored on USB CDC.
#include "pins.h"
#include "src/rumbo/device.h"

namespace {

struct DuePins : rumbo::PinOut {
  // Direct PIO writes: digitalWrite takes ~1 µs, too slow for a 25 µs interrupt.
  void write(uint8_t pin, bool level) override {
    const PinDescription& p = g_APinDescription[pin];
    if (level)
      p.pPort->PIO_SODR = p.ulPin;
    else
      p.pPort->PIO_CODR = p.ulPin;
  }
};

// The CDC data IN endpoint of the Due's native port (USBDesc.h: CDC_FIRST_ENDPOINT + 2).
constexpr uint32_t kCdcTxEndpoint = 3;
// One full-speed bulk packet: small enough to fit any free bank.
constexpr size_t kUsbChunk = 64;

struct DueHal : rumbo::DeviceHal {
  // SerialUSB.write must never block: a blocked loop starves the watchdog. On the SAM core
  // SerialUSB.availableForWrite() is no help: it returns the constant EPX_SIZE − 1 (CDC.cpp),
  // whatever the endpoint is doing, and write() ends in UDD_Send, which spins until the IN
  // bank is free (TXINI, uotghs_device.c), i.e. forever when the host has the port open but
  // stops reading. So ask the endpoint itself: with TXINI set a write of one packet fills a
  // free bank and returns at once. (With the port closed, write() returns 0 without
  // waiting: the queue keeps the frames, then drops and counts them.)
  size_t availableForWrite() override {
    if ((UOTGHS->UOTGHS_DEVEPTISR[kCdcTxEndpoint] & UOTGHS_DEVEPTISR_TXINI) == 0) return 0;
    return kUsbChunk;
  }
  size_t write(const uint8_t* d, size_t n) override { return SerialUSB.write(d, n); }
  void setLdsPwm(uint8_t duty) override { analogWrite(PIN_LDS_PWM, duty); }
};

DuePins pins;
DueHal hal;
rumbo::DeviceConfig config;
const rumbo::DevicePins kPins = {PIN_LEFT_STEP, PIN_LEFT_DIR, PIN_RIGHT_STEP, PIN_RIGHT_DIR, LEFT_DIR_INVERT, RIGHT_DIR_INVERT};
rumbo::Device device(config, kPins, pins, hal);

// TC1 channel 0 (interrupt TC3) at StepGenerator::kTickHz: MCK/2 = 42 MHz, RC = 1050.
void startStepTimer() {
  pmc_set_writeprotect(false);
  pmc_enable_periph_clk(ID_TC3);
  TC_Configure(TC1, 0, TC_CMR_WAVE | TC_CMR_WAVSEL_UP_RC | TC_CMR_TCCLKS_TIMER_CLOCK1);
  TC_SetRC(TC1, 0, VARIANT_MCK / 2 / rumbo::StepGenerator::kTickHz);
  TC1->TC_CHANNEL[0].TC_IER = TC_IER_CPCS;
  TC1->TC_CHANNEL[0].TC_IDR = ~TC_IER_CPCS;
  NVIC_SetPriority(TC3_IRQn, 0);
  NVIC_EnableIRQ(TC3_IRQn);
  TC_Start(TC1, 0);
}

}  // namespace

void TC3_Handler() {
  TC_GetStatus(TC1, 0);  // clears the interrupt
  device.stepTick();
}

void setup() {
  const uint8_t outs[] = {PIN_LEFT_STEP, PIN_LEFT_DIR, PIN_RIGHT_STEP, PIN_RIGHT_DIR, PIN_DRV_ENABLE, PIN_DRV_M0, PIN_DRV_M1, PIN_DRV_M2, PIN_LDS_PWM};
  for (uint8_t p : outs) pinMode(p, OUTPUT);
  digitalWrite(PIN_DRV_M0, DRV_M0_LEVEL);
  digitalWrite(PIN_DRV_M1, DRV_M1_LEVEL);
  digitalWrite(PIN_DRV_M2, DRV_M2_LEVEL);
  digitalWrite(PIN_DRV_ENABLE, LOW);  // drivers on (active low)
  analogWrite(PIN_LDS_PWM, 0);
  Serial1.begin(115200);     // LDS, 8N1
  SerialUSB.begin(115200);   // baud ignored on USB CDC; never 1200
  device.begin(micros());
  startStepTimer();
}

void loop() {
  uint8_t buf[64];
  int n = 0;
  while (n < static_cast<int>(sizeof buf) && SerialUSB.available() > 0) buf[n++] = static_cast<uint8_t>(SerialUSB.read());
  uint32_t now = micros();
  if (n > 0) device.onHostBytes(buf, static_cast<size_t>(n), now);
  // At most one frame's worth per pass keeps the loop short; the UART buffers 128 bytes
  // (about 11 ms at 115200), far longer than a pass.
  for (int i = 0; i < 22 && Serial1.available() > 0; i++) device.onLdsByte(static_cast<uint8_t>(Serial1.read()), now);
  device.poll(now);
}
