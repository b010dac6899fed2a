/* Memory of QEMU's mps2-an500 (Cortex-M7): code at 0x0 (4 MiB), RAM at 0x20000000 (4 MiB).
   No heap: nothing here defines `end` for an sbrk, and the link wraps malloc & co. to nothing.
   The stack is the last 64 KiB of RAM, painted at start for the high-water mark.
   The last 4 KiB of code memory is the key slot, written at provisioning (under QEMU by
   `-device loader`), never by the image: see firmware/board/mps2_an500/key_slot.hpp. Its last
   16 bytes hold the emulator's link request (emulator_link.hpp). */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M - 4K
  KEYSLOT (r) : ORIGIN = 0x003FF000, LENGTH = 4K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

_stack_size = 64K;

_key_slot = ORIGIN(KEYSLOT);
/* The emulator's request for the bulk link (firmware/board/mps2_an500/emulator_link.hpp): the
   slot's last 16 bytes, outside the key's 40. */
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
  /* What a board places in a memory of its own (firmware/board/common/flight_loop.hpp); this
     image places nothing (its RAM holds everything), so the section is empty, but the start-up
     zeroes it on every board. */
  .ccm (NOLOAD) : ALIGN(8) {
    _sccm = .;
    *(.ccm*)
    . = ALIGN(8);
    _eccm = .;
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
  } > RAM
}
