/* Just enough of the SAM3X8E's memory map to link the core and measure it:
   512 KB flash at 0x00080000, 96 KB SRAM (SRAM0 64 KB + SRAM1 32 KB, contiguous alias). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00080000, LENGTH = 512K
  RAM   (rwx) : ORIGIN = 0x20070000, LENGTH = 96K
}
ENTRY(Reset_Handler)
SECTIONS
{
  .text : {
    KEEP(*(.vectors))
    *(.text*) *(.rodata*)
    . = ALIGN(4);
    __init_array_start = .; KEEP(*(.init_array*)) __init_array_end = .;
    _etext = .;
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  .data : AT(_etext) { _sdata = .; *(.data*) . = ALIGN(4); _edata = .; } > RAM
  .bss (NOLOAD) : { _sbss = .; *(.bss*) *(COMMON) . = ALIGN(4); _ebss = .; end = .; } > RAM
  _estack = ORIGIN(RAM) + LENGTH(RAM);
}
