// Start-up of every airtube Cortex-M image (the vector table is the board's): reset handler (FPU
// on, .data copied, .bss and .ccm zeroed, the stack painted for the high-water mark), static
// constructors, main. No heap, no stdio. The linker script of each board defines the symbols.
#include <cstdint>

extern "C" {
// From the board's linker script (toolchain/*.ld).
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _sccm, _eccm, _sstack, _estack;
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int airtubeMain();  // the application (C++ may not call main)
void Reset_Handler();
void Default_Handler();
// Static objects register destructors with __cxa_atexit; the image never exits, so recording
// them is pointless, and newlib's version could allocate. This one does nothing.
int __cxa_atexit(void (*)(void*), void*, void*) {
  return 0;
}
void* __dso_handle = nullptr;
}

namespace {
constexpr std::uint32_t kStackPaint = 0xA5A5A5A5u;
// kLinkerBounds: the linker script's symbols (_sdata/_edata, _sbss/_ebss, _sccm/_eccm,
// _sstack/_estack, the init arrays) are the two ends of one region each, which C++ can only
// declare as separate objects: comparing them is what every startup code does, and cppcheck's
// comparePointers is suppressed on exactly those lines.
}  // namespace

/// Bytes of stack ever used: the painted words overwritten, counted from the top.
extern "C" std::uint32_t airtubeStackPeakBytes() {
  const std::uint32_t* p = &_sstack;
  // cppcheck-suppress comparePointers ; see kLinkerBounds
  while (p < &_estack && *p == kStackPaint) ++p;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&_estack) -
                                    reinterpret_cast<std::uintptr_t>(p));
}

extern "C" void Default_Handler() {
  for (;;) {
  }
}

extern "C" __attribute__((naked, noreturn)) void Reset_Handler() {
  // Enable CP10/CP11 (the FPU) before any floating-point instruction; then continue in C++.
  __asm volatile(
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b airtubeStart\n");
}

extern "C" __attribute__((noreturn, used)) void airtubeStart() {
  volatile std::uint32_t* src = &_sidata;
  // cppcheck-suppress comparePointers ; see kLinkerBounds
  for (volatile std::uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  // cppcheck-suppress comparePointers ; see kLinkerBounds
  for (volatile std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  // cppcheck-suppress comparePointers ; see kLinkerBounds
  for (volatile std::uint32_t* dst = &_sccm; dst < &_eccm;) *dst++ = 0;
  // Paint the stack below the current frame (leave 256 bytes for this function).
  std::uint32_t sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  for (volatile std::uint32_t* p = &_sstack; reinterpret_cast<std::uint32_t>(p) < sp - 256;) {
    *p++ = kStackPaint;
  }
  // cppcheck-suppress comparePointers ; see kLinkerBounds
  for (auto f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  // cppcheck-suppress comparePointers ; see kLinkerBounds
  for (auto f = __init_array_start; f < __init_array_end; ++f) (*f)();
  airtubeMain();
  for (;;) {
  }
}
