// Digital outputs as the core sees them: the sketch maps them to PIO registers, the
// host tests record every write with its time.
#pragma once
#include <stdint.h>

namespace rumbo {

class PinOut {
 public:
  virtual void write(uint8_t pin, bool level) = 0;

 protected:
  ~PinOut() = default;
};

}  // namespace rumbo
