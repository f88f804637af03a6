// Byte loops: the firmware copies at most a few hundred bytes at a time.
#include <string.h>

extern "C" {

void* memcpy(void* dst, const void* src, size_t n) {
  unsigned char* d = static_cast<unsigned char*>(dst);
  const unsigned char* s = static_cast<const unsigned char*>(src);
  // The empty asm keeps the optimiser from recognising the loop as a memcpy and turning
  // it into a call to itself.
  for (size_t i = 0; i < n; i++) {
    __asm__("" ::: "memory");
    d[i] = s[i];
  }
  return dst;
}

void* memmove(void* dst, const void* src, size_t n) {
  unsigned char* d = static_cast<unsigned char*>(dst);
  const unsigned char* s = static_cast<const unsigned char*>(src);
  if (d < s) {
    for (size_t i = 0; i < n; i++) {
      __asm__("" ::: "memory");
      d[i] = s[i];
    }
  } else {
    for (size_t i = n; i > 0; i--) {
      __asm__("" ::: "memory");
      d[i - 1] = s[i - 1];
    }
  }
  return dst;
}

void* memset(void* dst, int c, size_t n) {
  unsigned char* d = static_cast<unsigned char*>(dst);
  for (size_t i = 0; i < n; i++) {
    __asm__("" ::: "memory");
    d[i] = static_cast<unsigned char>(c);
  }
  return dst;
}

int memcmp(const void* a, const void* b, size_t n) {
  const unsigned char* x = static_cast<const unsigned char*>(a);
  const unsigned char* y = static_cast<const unsigned char*>(b);
  for (size_t i = 0; i < n; i++)
    if (x[i] != y[i]) return x[i] < y[i] ? -1 : 1;
  return 0;
}

}  // extern "C"
