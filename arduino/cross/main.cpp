// Cross-build harness: links the hardware-independent core as the sketch uses it (one
// Device, the step ISR, the loop) so arm-none-eabi-size reports what it costs on the Due.
// Not firmware: the real entry points are in rumbo_due/rumbo_due.ino.
#include <stdint.h>
#include <string.h>

#include "../rumbo_due/src/rumbo/device.h"

// No libstdc++ for arm-none-eabi in Debian's base packages: placement new and the
// pure-virtual hook by hand.
inline void* operator new(size_t, void* p) noexcept { return p; }
extern "C" void __cxa_pure_virtual() {
  for (;;) {
  }
}

namespace {
volatile uint32_t sink;
struct Pins : rumbo::PinOut {
  void write(uint8_t pin, bool level) override { sink = sink + pin + level; }
};
struct Hal : rumbo::DeviceHal {
  size_t availableForWrite() override { return sink & 63; }
  size_t write(const uint8_t* d, size_t n) override {
    sink = sink + d[0];
    return n;
  }
  void setLdsPwm(uint8_t duty) override { sink = duty; }
};
Pins pins;
Hal hal;
rumbo::DeviceConfig cfg;
const rumbo::DevicePins kPins = {2, 5, 3, 6, false, true};
rumbo::Device* device;
alignas(rumbo::Device) uint8_t deviceStorage[sizeof(rumbo::Device)];
}  // namespace

extern "C" void TC3_Handler() { device->stepTick(); }

int main() {
  device = new (deviceStorage) rumbo::Device(cfg, kPins, pins, hal);
  device->begin(0);
  for (uint32_t t = 0;; t += 1000) {
    uint8_t b = static_cast<uint8_t>(sink);
    device->onLdsByte(b, t);
    device->onHostBytes(&b, 1, t);
    device->poll(t);
  }
}

extern "C" {
extern uint32_t _etext, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
void Reset_Handler() {
  memcpy(&_sdata, &_etext, static_cast<size_t>(reinterpret_cast<char*>(&_edata) - reinterpret_cast<char*>(&_sdata)));
  memset(&_sbss, 0, static_cast<size_t>(reinterpret_cast<char*>(&_ebss) - reinterpret_cast<char*>(&_sbss)));
  for (auto f = __init_array_start; f < __init_array_end; f++) (*f)();
  main();
  for (;;) {
  }
}
// Cortex-M3 vector table: initial stack, reset, then (for the size figure) TC3 at IRQ 30.
#define V0 nullptr
__attribute__((section(".vectors"), used)) void (*const vectors[16 + 31])() = {
    reinterpret_cast<void (*)()>(&_estack), Reset_Handler, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0,
    V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0, V0,
    TC3_Handler};
}
