// The virtual board that the browser's Virtual robot runs (in WebAssembly): its emulated
// drivers count what the step pins say, the firmware's own counts agree, no pulse breaks the
// DRV8825's timing, and its USB port behaves like the Due's (queue, drops, closed port).
#include "../virtual/virtual_board.h"
#include "check.h"

using namespace rumbo;

namespace {

struct Bench {
  VirtualBoard b;
  uint16_t seq = 0;
  Bench() {
    DeviceConfig cfg;
    b.boot(cfg, 0);
  }
  void send(Message m) {
    m.seq = seq++;
    uint8_t buf[kMaxEncodedFrame + 1];
    b.hostBytes(buf, encodeFrame(m, buf));
  }
  void drive(uint16_t s, int32_t l, int32_t r) {
    Message m;
    m.type = MSG_DRIVE;
    m.f[DRIVE_SEQ] = s;
    m.f[DRIVE_LEFT_UM_S] = l;
    m.f[DRIVE_RIGHT_UM_S] = r;
    send(m);
  }
  void heartbeat() {
    Message m;
    m.type = MSG_HEARTBEAT;
    send(m);
  }
  // Host alive: a heartbeat every 50 ms.
  void runAlive(uint32_t ms) {
    for (uint32_t t = 0; t < ms; t += 50) {
      heartbeat();
      b.run(50000);
    }
  }
};

}  // namespace

TEST(virtual_board_drivers_see_the_wheels_the_firmware_counts) {
  Bench x;
  x.drive(1, 200000, -100000);  // left forward, right backward (the mirrored motor's DIR inverted)
  x.runAlive(1000);
  CHECK(x.b.leftMotor().position > 0 && x.b.rightMotor().position < 0);
  x.drive(2, -300000, 300000);  // both reverse direction
  x.runAlive(1000);
  const Device& d = x.b.device();
  CHECK(x.b.leftMotor().position != 0);
  CHECK_EQ(x.b.leftMotor().position, d.left().position());
  CHECK_EQ(x.b.rightMotor().position, d.right().position());
  CHECK_EQ(x.b.leftMotor().violations + x.b.rightMotor().violations, 0u);
}

TEST(virtual_board_usb_reading_not_reading_and_closed) {
  Bench x;
  x.b.run(300000);
  CHECK(x.b.usbOutLen() > 0);  // HELLO, ODOM, STATUS, …
  x.b.takeUsbOut();
  x.b.setUsb(USB_NOT_READING);
  x.b.run(6000000);  // ~1.2 kB/s of ODOM, STATUS, HELLO: the 4 KB queue fills, then frames are dropped and counted
  CHECK_EQ(x.b.usbOutLen(), 0u);
  CHECK(x.b.device().tx().dropped > 0);
  CHECK(x.b.device().tx().used() > TxQueue::kBytes - 300);
  x.b.setUsb(USB_CLOSED);  // nobody has the port open: the queue drains into nowhere
  x.b.run(10000);
  CHECK_EQ(x.b.device().tx().used(), 0u);
  CHECK_EQ(x.b.usbOutLen(), 0u);
  uint32_t dropped = x.b.device().tx().dropped;
  x.b.run(2000000);
  CHECK_EQ(x.b.device().tx().dropped, dropped);  // not counted as the host's loss
  x.b.setUsb(USB_READING);
  x.b.run(50000);
  CHECK(x.b.usbOutLen() > 0);
}
