/* Memory of QEMU's netduinoplus2 (STM32F405): flash at 0x08000000 (1 MiB, aliased at 0x0 for
   the boot), SRAM at 0x20000000. The chip has 128 KiB of SRAM there and 64 KiB of core-coupled
   RAM (CCM) at 0x10000000; QEMU 7.2 models neither CCM nor the split, but gives 192 KiB at
   0x20000000. So data and bss are linked into the first 128 KiB (the chip's SRAM, checked
   below) and the 64 KiB stack into the 64 KiB above it, where on the chip the CCM would hold it.
   No heap: nothing here defines `end` for an sbrk, and the link wraps malloc & co. to nothing.
   The last 4 KiB of flash is the key slot (firmware/board/common/key_slot.hpp), its last 16
   bytes the emulator's link request (emulator_link.hpp); on the chip this would be a sector
   of its own, never written by the image. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1M - 4K
  KEYSLOT (r) : ORIGIN = 0x080FF000, LENGTH = 4K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
  STACK (rw)  : ORIGIN = 0x20020000, LENGTH = 64K
}

_stack_size = 64K;

_key_slot = ORIGIN(KEYSLOT);
_emulator_link = ORIGIN(KEYSLOT) + 4K - 16;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : {
    *(.text*)
    *(.rodata*)
    KEEP(*(.init))
    KEEP(*(.fini))
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  .preinit_array : {
    __preinit_array_start = .;
    KEEP(*(.preinit_array*))
    __preinit_array_end = .;
  } > FLASH
  .init_array : {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    __init_array_end = .;
  } > FLASH
  _sidata = LOADADDR(.data);
  .data : ALIGN(8) {
    _sdata = .;
    *(.data*)
    . = ALIGN(8);
    _edata = .;
  } > RAM AT > FLASH
  .bss (NOLOAD) : ALIGN(8) {
    _sbss = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(8);
    _ebss = .;
  } > RAM
  /* Kept through a reset: not loaded, not zeroed (firmware/board/common/flight_loop.hpp). */
  .noinit (NOLOAD) : ALIGN(8) {
    *(.noinit*)
    . = ALIGN(8);
  } > RAM
  .stack (NOLOAD) : ALIGN(8) {
    _sstack = .;
    . = . + _stack_size;
    . = ALIGN(8);
    _estack = .;
  } > STACK
}
