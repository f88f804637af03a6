#include "due_board.h"

#include <Arduino.h>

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

// The CDC data IN endpoint of the Due's native port (USBDesc.h: CDC_TX = CDC_FIRST_ENDPOINT + 2).
constexpr uint32_t kCdcTxEndpoint = 3;
// One full-speed bulk packet (a short one at high speed, where EPX_SIZE is 512): fits any
// free bank at either speed.
constexpr size_t kUsbChunk = 64;

struct DueHal : rumbo::DeviceHal {
  // SerialUSB.write must never block: a blocked loop starves the watchdog. On the SAM core
  // SerialUSB.availableForWrite() is no help: it returns the constant EPX_SIZE − 1 (CDC.cpp),
  // whatever the endpoint is doing, and write() ends in UDD_Send, which spins until the IN
  // bank is free (TXINI, uotghs_device.c), i.e. forever when the host has the port open but
  // stops reading, or the cable is pulled (the core never notices: lineState keeps its last
  // value). So ask the endpoint itself: with TXINI set a write of one packet fills a free
  // bank and returns at once.
  size_t availableForWrite() override {
    // No host has the port open (DTR and RTS low, as at boot): CDC write() drops the bytes
    // without touching the endpoint, so let the queue drain into it like a UART into an
    // unplugged cable. Otherwise the queue would hold 4 KB of stale frames (boot HELLOs,
    // old ODOM and LDS) and hand them to the next host that opens the port.
    if (!hostOpen()) return kUsbChunk;
    if ((UOTGHS->UOTGHS_DEVEPTISR[kCdcTxEndpoint] & UOTGHS_DEVEPTISR_TXINI) == 0) return 0;
    return kUsbChunk;
  }
  size_t write(const uint8_t* d, size_t n) override {
    if (!hostOpen()) return n;
    return SerialUSB.write(d, n);
  }
  void setLdsPwm(uint8_t duty) override { analogWrite(PIN_LDS_PWM, duty); }
  // The condition CDC write() itself uses (_usbLineInfo.lineState > 0).
  static bool hostOpen() { return SerialUSB.dtr() || SerialUSB.rts(); }
};

DuePins pins;
DueHal hal;
rumbo::DeviceConfig config;
const rumbo::DevicePins kPins = {PIN_LEFT_STEP, PIN_LEFT_DIR, PIN_RIGHT_STEP, PIN_RIGHT_DIR, LEFT_DIR_INVERT, RIGHT_DIR_INVERT};
rumbo::Device device(config, kPins, pins, hal);

// TC1 channel 0 (peripheral and interrupt TC3) at StepGenerator::kTickHz: MCK/2 = 42 MHz,
// RC = 1050, waveform mode counting up to RC, an interrupt on each RC compare.
void startStepTimer() {
  pmc_set_writeprotect(false);
  pmc_enable_periph_clk(ID_TC3);
  TC_Configure(TC1, 0, TC_CMR_WAVE | TC_CMR_WAVSEL_UP_RC | TC_CMR_TCCLKS_TIMER_CLOCK1);
  TC_SetRC(TC1, 0, VARIANT_MCK / 2 / rumbo::StepGenerator::kTickHz);
  TC1->TC_CHANNEL[0].TC_IER = TC_IER_CPCS;
  TC1->TC_CHANNEL[0].TC_IDR = ~TC_IER_CPCS;
  // Every IRQ resets to priority 0 and the core leaves USB (uotghs_device.c UDD_Init) and
  // the UARTs there, so equal priorities would let a USB interrupt (control transfers, the
  // CDC accept() copy) hold the step interrupt back for more than a 25 µs tick. Steps first,
  // then the LDS UART (one-byte receive register: 87 µs to read each byte at 115200), then USB.
  NVIC_SetPriority(TC3_IRQn, 0);
  NVIC_SetPriority(USART0_IRQn, 1);
  NVIC_SetPriority(UOTGHS_IRQn, 2);
  NVIC_EnableIRQ(TC3_IRQn);
  TC_Start(TC1, 0);
}

}  // namespace

// main() calls this before init(). The core's default disables the SAM3X watchdog, and its
// mode register can be written only once after a reset, so this is the only place to turn
// it on: loop() must then kick it every kHardwareWatchdogMs, or the board resets (the step
// interrupt will have stopped the wheels kLoopStallUs into the stall).
void watchdogSetup() { watchdogEnable(rumbo::kHardwareWatchdogMs); }

// The vector table's weak TC3_Handler (cortex_handlers.c) is replaced by this one; sam3x8e.h
// declares it extern "C" too, but without that declaration a C++ definition would not link
// to the vector and the first interrupt would halt the board (__halt).
extern "C" void TC3_Handler() {
  TC_GetStatus(TC1, 0);  // reading TC_SR clears the compare flag
  device.stepTick();
}

namespace dueBoard {

void begin() {
  const uint8_t outs[] = {PIN_LEFT_STEP, PIN_LEFT_DIR, PIN_RIGHT_STEP, PIN_RIGHT_DIR, PIN_DRV_ENABLE, PIN_DRV_M0, PIN_DRV_M1, PIN_DRV_M2, PIN_LDS_PWM};
  for (uint8_t p : outs) pinMode(p, OUTPUT);
  digitalWrite(PIN_DRV_M0, DRV_M0_LEVEL);
  digitalWrite(PIN_DRV_M1, DRV_M1_LEVEL);
  digitalWrite(PIN_DRV_M2, DRV_M2_LEVEL);
  digitalWrite(PIN_DRV_ENABLE, LOW);  // drivers on (active low)
  analogWrite(PIN_LDS_PWM, 0);        // PWM controller channel 6 (PWML6), 1 kHz, 8 bits
  Serial1.begin(115200);              // LDS, 8N1
  SerialUSB.begin(115200);            // baud ignored on USB CDC; never 1200
  // Why this start (RSTC_SR.RSTTYP: power-on, backup, watchdog, software, user): the host
  // hears it in HELLO, so a watchdog reset does not go unnoticed.
  device.begin(micros(), static_cast<uint8_t>((RSTC->RSTC_SR & RSTC_SR_RSTTYP_Msk) >> RSTC_SR_RSTTYP_Pos));
  startStepTimer();
}

void loop() {
  watchdogReset();
  uint8_t buf[64];
  int n = 0;
  while (n < static_cast<int>(sizeof buf) && SerialUSB.available() > 0) buf[n++] = static_cast<uint8_t>(SerialUSB.read());
  uint32_t now = micros();
  if (n > 0) device.onHostBytes(buf, static_cast<size_t>(n), now);
  // At most one frame's worth per pass keeps the pass short; the UART buffers 128 bytes
  // (about 11 ms at 115200), far longer than a pass.
  for (int i = 0; i < 22 && Serial1.available() > 0; i++) device.onLdsByte(static_cast<uint8_t>(Serial1.read()), now);
  device.poll(now);
}

}  // namespace dueBoard
