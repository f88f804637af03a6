// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor.
// Check value crc16("123456789") = 0x29B1. Same as src/serial/link/crc16.ts.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace rumbo {

constexpr uint16_t kCrc16Check = 0x29B1;

uint16_t crc16(const uint8_t* data, size_t n, uint16_t crc = 0xFFFF);

}  // namespace rumbo
