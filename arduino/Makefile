# rumbo firmware: host tests (g++) and the Cortex-M3 cross build (Debian gcc-arm-none-eabi).
#   make -C arduino test    builds and runs the host tests
#   make -C arduino cross   compiles the core for the Due's SAM3X8E and prints flash/RAM use

CORE_DIR := rumbo_due/src/rumbo
CORE_SRC := $(wildcard $(CORE_DIR)/*.cpp)
TEST_SRC := $(wildcard tests/*.cpp)
BUILD := build

CXX ?= g++
HOST_FLAGS := -std=c++17 -O2 -Wall -Wextra -Werror -g

# The gcc driver compiles .cpp as C++ but links no libstdc++ (Debian ships none for
# arm-none-eabi without libstdc++-arm-none-eabi-newlib); the core needs none.
ARM_CXX := arm-none-eabi-gcc
ARM_SIZE := arm-none-eabi-size
ARM_FLAGS := -mcpu=cortex-m3 -mthumb -Os -std=gnu++17 -ffunction-sections -fdata-sections \
  -fno-exceptions -fno-rtti -fno-threadsafe-statics -Wall -Wextra -Werror
# The Due's RAM budget for the core (of 96 KB): the Arduino core and USB stack need the rest.
RAM_LIMIT := 32768

.PHONY: test cross clean

test: $(BUILD)/host_tests
	$(BUILD)/host_tests

$(BUILD)/host_tests: $(CORE_SRC) $(TEST_SRC) $(wildcard $(CORE_DIR)/*.h) $(wildcard tests/*.h)
	@mkdir -p $(BUILD)
	$(CXX) $(HOST_FLAGS) -o $@ $(CORE_SRC) $(TEST_SRC)

cross: $(BUILD)/rumbo_core.elf
	$(ARM_SIZE) -A $< | grep -E '^(\.text|\.data|\.bss|\.stack|section|Total)' || true
	$(ARM_SIZE) $<
	@$(ARM_SIZE) $< | awk -v lim=$(RAM_LIMIT) 'NR==2 { ram=$$2+$$3; printf "flash %d bytes of 524288 (%.1f%%), RAM %d bytes of 98304 (%.1f%%), core budget %d\n", $$1+$$2, 100*($$1+$$2)/524288, ram, 100*ram/98304, lim; if (ram > lim) { print "RAM over budget"; exit 1 } }'

$(BUILD)/rumbo_core.elf: $(CORE_SRC) cross/main.cpp cross/sam3x8e.ld $(wildcard $(CORE_DIR)/*.h)
	@mkdir -p $(BUILD)
	$(ARM_CXX) $(ARM_FLAGS) -nostartfiles -T cross/sam3x8e.ld -Wl,--gc-sections --specs=nano.specs --specs=nosys.specs \
	  -o $@ $(CORE_SRC) cross/main.cpp

clean:
	rm -rf $(BUILD)
