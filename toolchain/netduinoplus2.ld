/* Memory of QEMU's netduinoplus2 (STM32F405): flash at 0x08000000 (1 MiB, aliased at 0x0 for
   the boot), SRAM at 0x20000000. The chip has 128 KiB of SRAM there and 64 KiB of core-coupled
   RAM (CCM) at 0x10000000, which only the core reaches (no DMA, no bit-banding). QEMU 7.2 models
   neither the CCM nor the split, but gives 192 KiB at 0x20000000; so here the CCM region is the
   64 KiB above the first 128 KiB, where nothing else is linked, and on the chip its ORIGIN would
   be 0x10000000 (nothing else in this script changes).
   - RAM (the chip's SRAM): data, bss and .noinit: the flight computer object without its tracking
     solver. Checked by the region's length: a link that does not fit fails.
   - CCM: the tracking solver's workspace (.ccm, firmware/board/common/flight_loop.hpp), then the
     stack, which takes the rest of it and must be at least _stack_min (checked below).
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
  CCM   (rw)  : ORIGIN = 0x20020000, LENGTH = 64K
}

/* The least stack the CCM must leave: the deepest stack measured in flight (./tools/m7-bench,
   "stack peak", which the budget tools/m7-bench-budget.json holds below this) and room to spare. */
_stack_min = 20K;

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
  /* Zeroed at start, as .bss is (firmware/board/common/startup.cpp). */
  .ccm (NOLOAD) : ALIGN(8) {
    _sccm = .;
    *(.ccm*)
    . = ALIGN(8);
    _eccm = .;
  } > CCM
  .stack (NOLOAD) : ALIGN(8) {
    _sstack = .;
    . = ORIGIN(CCM) + LENGTH(CCM);
    _estack = .;
  } > CCM
  ASSERT(_estack - _sstack >= _stack_min, "the stack left in the CCM is below _stack_min")
}
