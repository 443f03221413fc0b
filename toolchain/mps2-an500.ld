/* QEMU mps2-an500 (Cortex-M7, FPv5-D16). The board has 4 MiB of code SSRAM at 0x00000000 and
   4 MiB of data SSRAM at 0x20000000; the regions below are the project's budget (issue: <= 256 KiB
   flash with the onboard catalog, <= 64 KiB RAM), so the link itself fails when a change breaks
   it. No heap section exists: nothing may allocate. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}

__stack_size = 16K;

ENTRY(Reset_Handler)

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > FLASH

  .text : {
    *(.text*)
    KEEP(*(.init)) KEEP(*(.fini))
    *(.rodata*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx*) __exidx_end = .; } > FLASH

  .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array*)); PROVIDE_HIDDEN(__preinit_array_end = .); } > FLASH
  .init_array : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))); KEEP(*(.init_array*)); PROVIDE_HIDDEN(__init_array_end = .); } > FLASH
  .fini_array : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(.fini_array*)); PROVIDE_HIDDEN(__fini_array_end = .); } > FLASH

  __data_load = LOADADDR(.data);
  .data : ALIGN(8) {
    __data_start = .;
    *(.data*)
    . = ALIGN(8);
    __data_end = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) : ALIGN(8) {
    __bss_start = .;
    *(.bss*) *(COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  /* The stack sits at the top of RAM; the start-up code paints it so the firmware can report
     its high-water mark. */
  .stack (NOLOAD) : ALIGN(8) {
    __stack_limit = .;
    . = . + __stack_size;
    __stack_top = .;
  } > RAM

  ASSERT(__stack_top <= ORIGIN(RAM) + LENGTH(RAM), "RAM budget exceeded")
}
