# rumbo firmware builds and tests.
#   make -C arduino test          host tests (g++) of the hardware-independent core
#   make -C arduino cross         the core alone for the Cortex-M3, with its flash/RAM use
#   make -C arduino sketch        the whole sketch as the Arduino IDE builds it (SAM core 1.6.12,
#                                 board arduino_due_x): build/sketch/rumbo_due.{elf,bin} + size report
#   make -C arduino flash PORT=/dev/ttyACM0   the 1200-baud touch, then bossac write/verify/boot
#   make -C arduino wasm          the core + virtual board as WebAssembly for the browser's
#                                 Virtual robot (writes the committed src/serial/firmware/rumbo_due.wasm)
#   make -C arduino wasm-check    rebuilds it in build/ and fails if the committed file is stale
#
# ARDUINO_SAM is the Arduino SAM core the IDE installed (Boards Manager: "Arduino SAM Boards
# (32-bits ARM Cortex-M3)" 1.6.12). Here it is ../shared/arduino-sam; on a maker's machine:
#   make -C arduino sketch ARDUINO_SAM=~/.arduino15/packages/arduino/hardware/sam/1.6.12
# (macOS: ~/Library/Arduino15/..., Windows: %LOCALAPPDATA%/Arduino15/...). No spaces in the path.
ARDUINO_SAM ?= ../../shared/arduino-sam

CORE_DIR := rumbo_due/src/rumbo
CORE_SRC := $(wildcard $(CORE_DIR)/*.cpp)
CORE_HDR := $(wildcard $(CORE_DIR)/*.h)
VIRTUAL_SRC := virtual/virtual_board.cpp
VIRTUAL_HDR := virtual/virtual_board.h
TEST_SRC := $(wildcard tests/*.cpp)
BUILD := build

CXX ?= g++
HOST_FLAGS := -std=c++17 -O2 -Wall -Wextra -Werror -g

.PHONY: test cross sketch flash wasm wasm-check clean

test: $(BUILD)/host_tests
	$(BUILD)/host_tests

$(BUILD)/host_tests: $(CORE_SRC) $(VIRTUAL_SRC) $(TEST_SRC) $(CORE_HDR) $(VIRTUAL_HDR) $(wildcard tests/*.h)
	@mkdir -p $(BUILD)
	$(CXX) $(HOST_FLAGS) -o $@ $(CORE_SRC) $(VIRTUAL_SRC) $(TEST_SRC)

# ---- the core alone on the Cortex-M3 -----------------------------------------------------
# The gcc driver compiles .cpp as C++ but links no libstdc++ (Debian ships none for
# arm-none-eabi without libstdc++-arm-none-eabi-newlib); the core needs none.
ARM_CC := arm-none-eabi-gcc
ARM_CXX := arm-none-eabi-g++
ARM_AR := arm-none-eabi-ar
ARM_OBJCOPY := arm-none-eabi-objcopy
ARM_SIZE := arm-none-eabi-size
ARM_NM := arm-none-eabi-nm
ARM_FLAGS := -mcpu=cortex-m3 -mthumb -Os -std=gnu++11 -ffunction-sections -fdata-sections \
  -fno-exceptions -fno-rtti -fno-threadsafe-statics -Wall -Wextra -Werror
# The Due's RAM budget for the core (of 96 KB): the Arduino core and USB stack need the rest.
RAM_LIMIT := 32768

cross: $(BUILD)/rumbo_core.elf
	$(ARM_SIZE) -A $< | grep -E '^(\.text|\.data|\.bss|\.stack|section|Total)' || true
	$(ARM_SIZE) $<
	@$(ARM_SIZE) $< | awk -v lim=$(RAM_LIMIT) 'NR==2 { ram=$$2+$$3; printf "flash %d bytes of 524288 (%.1f%%), RAM %d bytes of 98304 (%.1f%%), core budget %d\n", $$1+$$2, 100*($$1+$$2)/524288, ram, 100*ram/98304, lim; if (ram > lim) { print "RAM over budget"; exit 1 } }'

$(BUILD)/rumbo_core.elf: $(CORE_SRC) cross/main.cpp cross/sam3x8e.ld $(CORE_HDR)
	@mkdir -p $(BUILD)
	$(ARM_CC) $(ARM_FLAGS) -nostartfiles -T cross/sam3x8e.ld -Wl,--gc-sections --specs=nano.specs --specs=nosys.specs \
	  -o $@ $(CORE_SRC) cross/main.cpp

# ---- the whole sketch, as the Arduino IDE builds it --------------------------------------
# platform.txt's recipes (compiler.{c,cpp,S}.flags, recipe.*.o.pattern, recipe.ar.pattern,
# recipe.c.combine.pattern, recipe.objcopy.bin.pattern) with boards.txt's arduino_due_x.*
# values: build.mcu=cortex-m3, build.f_cpu=84000000L, build.board=SAM_DUE,
# build.extra_flags=-D__SAM3X8E__ -mthumb {usb flags}, vid/pid 2341:003E,
# build.ldscript=linker_scripts/gcc/flash.ld, build.variant_system_lib=libsam_sam3x8e_gcc_rel.a.
# The IDE's toolchain is gcc 4.8.3 (2014q1); Debian's newer arm-none-eabi-gcc takes the same
# flags. Differences, on purpose: our own files get -Wall -Wextra -Werror instead of the IDE's
# default -w (the core's files keep -w), and -MMD dependency files are not written.
SAM_CORE := $(ARDUINO_SAM)/cores/arduino
SAM_VARIANT := $(ARDUINO_SAM)/variants/arduino_due_x
SAM_SYSTEM := $(ARDUINO_SAM)/system
SK := $(BUILD)/sketch
# The IDE version the ARDUINO define names (1.8.19); nothing in the core or sketch tests it.
IDE_VERSION := 10819
SAM_DEFINES := -mcpu=cortex-m3 -mthumb -DF_CPU=84000000L -DARDUINO=$(IDE_VERSION) -DARDUINO_SAM_DUE -DARDUINO_ARCH_SAM \
  -D__SAM3X8E__ -mthumb -DUSB_VID=0x2341 -DUSB_PID=0x003e -DUSBCON '-DUSB_MANUFACTURER="Arduino LLC"' '-DUSB_PRODUCT="Arduino Due"'
SAM_INCLUDES := -I$(SAM_SYSTEM)/libsam -I$(SAM_SYSTEM)/CMSIS/CMSIS/Include/ -I$(SAM_SYSTEM)/CMSIS/Device/ATMEL/ \
  -I$(SAM_CORE) -I$(SAM_VARIANT)
SAM_C_FLAGS := -c -g -Os -std=gnu11 -ffunction-sections -fdata-sections -nostdlib --param max-inline-insns-single=500 -Dprintf=iprintf
SAM_CPP_FLAGS := -c -g -Os -std=gnu++11 -ffunction-sections -fdata-sections -nostdlib -fno-threadsafe-statics \
  --param max-inline-insns-single=500 -fno-rtti -fno-exceptions
SAM_S_FLAGS := -c -g -x assembler-with-cpp
# Our files: the core's headers are not ours, so they come in as system headers (their
# warnings are not errors); everything else in the sketch must be warning-free.
OWN_WARN := -Wall -Wextra -Werror
OWN_INCLUDES := -isystem $(SAM_SYSTEM)/libsam -isystem $(SAM_SYSTEM)/CMSIS/CMSIS/Include/ -isystem $(SAM_SYSTEM)/CMSIS/Device/ATMEL/ \
  -isystem $(SAM_CORE) -isystem $(SAM_VARIANT)

SAM_CORE_C := $(shell find $(SAM_CORE) -name '*.c' 2>/dev/null | sort)
SAM_CORE_CPP := $(shell find $(SAM_CORE) -name '*.cpp' 2>/dev/null | sort)
SAM_CORE_S := $(shell find $(SAM_CORE) -name '*.S' 2>/dev/null | sort)
SAM_VARIANT_CPP := $(shell find $(SAM_VARIANT) -maxdepth 1 -name '*.cpp' 2>/dev/null | sort)
CORE_OBJ := $(patsubst $(SAM_CORE)/%,$(SK)/core/%.o,$(SAM_CORE_C) $(SAM_CORE_CPP) $(SAM_CORE_S)) \
  $(patsubst $(SAM_VARIANT)/%,$(SK)/core/variant/%.o,$(SAM_VARIANT_CPP))
# The sketch folder as the IDE sees it: the .ino, the .cpp files beside it, src/ recursively.
SKETCH_FILES := $(shell find rumbo_due -type f | sort)
SKETCH_CPP := $(filter %.cpp,$(SKETCH_FILES))
SKETCH_OBJ := $(SK)/sketch/rumbo_due.ino.cpp.o $(patsubst rumbo_due/%,$(SK)/sketch/%.o,$(SKETCH_CPP))
# Flash and RAM of the Due (boards.txt upload.maximum_size; flash.ld's ram region), and the
# least RAM left above the static data for the stack (and the heap the core's new/malloc use).
FLASH_BYTES := 524288
RAM_BYTES := 98304
MIN_STACK := 16384

sketch: $(SK)/rumbo_due.bin
	@sh tools/size-report.sh $(SK)/rumbo_due.elf $(FLASH_BYTES) $(RAM_BYTES) $(MIN_STACK)

$(SK)/.core-present:
	@test -f $(SAM_CORE)/Arduino.h && test -f $(SAM_VARIANT)/variant.h || { \
	  echo "make sketch: no Arduino SAM core at ARDUINO_SAM=$(ARDUINO_SAM) (want cores/arduino/Arduino.h and variants/arduino_due_x/): install 'Arduino SAM Boards' 1.6.12 in the IDE's Boards Manager and pass ARDUINO_SAM=~/.arduino15/packages/arduino/hardware/sam/1.6.12" >&2; exit 2; }
	@mkdir -p $(@D) && touch $@

$(SK)/core/%.c.o: $(SAM_CORE)/%.c | $(SK)/.core-present
	@mkdir -p $(@D)
	$(ARM_CC) $(SAM_C_FLAGS) -w $(SAM_DEFINES) $(SAM_INCLUDES) $< -o $@
$(SK)/core/%.cpp.o: $(SAM_CORE)/%.cpp | $(SK)/.core-present
	@mkdir -p $(@D)
	$(ARM_CXX) $(SAM_CPP_FLAGS) -w $(SAM_DEFINES) $(SAM_INCLUDES) $< -o $@
$(SK)/core/%.S.o: $(SAM_CORE)/%.S | $(SK)/.core-present
	@mkdir -p $(@D)
	$(ARM_CC) $(SAM_S_FLAGS) $(SAM_DEFINES) $(SAM_INCLUDES) $< -o $@
$(SK)/core/variant/%.cpp.o: $(SAM_VARIANT)/%.cpp | $(SK)/.core-present
	@mkdir -p $(@D)
	$(ARM_CXX) $(SAM_CPP_FLAGS) -w $(SAM_DEFINES) $(SAM_INCLUDES) $< -o $@

$(SK)/core.a: $(CORE_OBJ)
	@rm -f $@
	$(ARM_AR) rcs $@ $^

# The IDE copies the sketch folder into its build folder and turns the .ino into C++ there
# (tools/ino-to-cpp.sh: #include <Arduino.h>, prototypes, #line), so the .ino's relative
# #includes resolve as they do in the IDE.
$(SK)/sketch/.copied: $(SKETCH_FILES) tools/ino-to-cpp.sh
	@rm -rf $(SK)/sketch && mkdir -p $(SK)/sketch
	cp -R rumbo_due/. $(SK)/sketch/
	sh tools/ino-to-cpp.sh rumbo_due/rumbo_due.ino > $(SK)/sketch/rumbo_due.ino.cpp
	@touch $@

$(SK)/sketch/rumbo_due.ino.cpp.o: $(SK)/sketch/.copied | $(SK)/.core-present
	$(ARM_CXX) $(SAM_CPP_FLAGS) $(OWN_WARN) $(SAM_DEFINES) $(OWN_INCLUDES) $(SK)/sketch/rumbo_due.ino.cpp -o $@
$(SK)/sketch/%.cpp.o: $(SK)/sketch/.copied | $(SK)/.core-present
	@mkdir -p $(@D)
	$(ARM_CXX) $(SAM_CPP_FLAGS) $(OWN_WARN) $(SAM_DEFINES) $(OWN_INCLUDES) $(SK)/sketch/$*.cpp -o $@

$(SK)/rumbo_due.elf: $(SKETCH_OBJ) $(SK)/core.a
	$(ARM_CC) -mcpu=cortex-m3 -mthumb -Os -Wl,--gc-sections -T$(SAM_VARIANT)/linker_scripts/gcc/flash.ld \
	  -Wl,-Map,$(SK)/rumbo_due.map -o $@ -L$(SK) -Wl,--cref -Wl,--check-sections -Wl,--gc-sections \
	  -Wl,--entry=Reset_Handler -Wl,--unresolved-symbols=report-all -Wl,--warn-common -Wl,--warn-section-align \
	  -Wl,--start-group -u _sbrk -u link -u _close -u _fstat -u _isatty -u _lseek -u _read -u _write -u _exit -u kill -u _getpid \
	  $(SKETCH_OBJ) $(SAM_VARIANT)/libsam_sam3x8e_gcc_rel.a $(SK)/core.a -Wl,--end-group -lm -lgcc
	@# What the sketch must own: a C++-mangled or missing TC3_Handler leaves the core's weak
	@# __halt in the vector table (the board hangs at the first interrupt); a missing
	@# watchdogSetup leaves the core's, which disables the hardware watchdog for good.
	@for s in TC3_Handler setup loop watchdogSetup; do $(ARM_NM) $@ | grep -Eq " T ($$s|_Z[0-9]+$${s}v)$$" || { echo "rumbo_due.elf: $$s is not the sketch's (still the core's weak default)" >&2; exit 1; }; done

$(SK)/rumbo_due.bin: $(SK)/rumbo_due.elf
	$(ARM_OBJCOPY) -O binary $< $@

# ---- flashing without the IDE ------------------------------------------------------------
# tools/flash.sh: the native port's 1200-baud touch (erase, reset into the SAM-BA
# bootloader), wait for the bootloader's port, then bossac erase/write/verify/boot/reset.
# DRY_RUN=1 prints the commands instead.
PORT ?=
flash:
	@DRY_RUN=$(DRY_RUN) sh tools/flash.sh check "$(PORT)"
	@$(MAKE) --no-print-directory $(SK)/rumbo_due.bin
	@DRY_RUN=$(DRY_RUN) sh tools/flash.sh "$(PORT)" $(SK)/rumbo_due.bin

# ---- the browser's Virtual robot: the same core in WebAssembly --------------------------
# Debian's clang/wasm-ld, freestanding (no libc: virtual/libc/ has the four mem* functions
# the core and the compiler use). Reproducible: no debug info, file paths mapped to ".",
# wasm-ld strips names and the producers section (--strip-all), so the same sources and clang
# give the same bytes on any machine.
WASM_OUT := ../src/serial/firmware/rumbo_due.wasm
WASM_SRC := $(CORE_SRC) $(VIRTUAL_SRC) virtual/wasm_api.cpp virtual/libc/libc.cpp
WASM_FLAGS := --target=wasm32 -O2 -std=c++17 -ffreestanding -nostdlib -fno-exceptions -fno-rtti \
  -fno-threadsafe-statics -fvisibility=hidden -Wall -Wextra -Werror -isystem virtual/libc \
  -ffile-prefix-map=$(CURDIR)=. -fno-ident -Wglobal-constructors
WASM_LDFLAGS := -Wl,--no-entry -Wl,--strip-all -Wl,--export-dynamic -Wl,-z,stack-size=32768 -Wl,--initial-memory=262144

wasm: $(WASM_OUT)

$(WASM_OUT): $(WASM_SRC) $(CORE_HDR) $(VIRTUAL_HDR) $(wildcard virtual/libc/*.h)
	@mkdir -p $(dir $@)
	clang $(WASM_FLAGS) $(WASM_LDFLAGS) -o $@ $(WASM_SRC)
	@wc -c < $@ | awk '{ printf "rumbo_due.wasm: %d bytes\n", $$1 }'

wasm-check: $(WASM_SRC) $(CORE_HDR) $(VIRTUAL_HDR)
	@mkdir -p $(BUILD)
	clang $(WASM_FLAGS) $(WASM_LDFLAGS) -o $(BUILD)/rumbo_due.wasm $(WASM_SRC)
	@cmp -s $(BUILD)/rumbo_due.wasm $(WASM_OUT) || { echo "src/serial/firmware/rumbo_due.wasm is stale: the firmware sources changed; run make -C arduino wasm and commit it ($$(clang --version | head -1))" >&2; exit 1; }
	@echo "rumbo_due.wasm is up to date ($$(wc -c < $(WASM_OUT)) bytes)"

clean:
	rm -rf $(BUILD)
