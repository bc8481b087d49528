/* Memory of QEMU's mps2-an500 (Cortex-M7) and mps2-an386 (Cortex-M4): 4 MiB SSRAM1 at 0 for
 * code and constants, SSRAM2/3 at 0x20000000 for data and stack. No heap section. */
MEMORY
{
  CODE (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 1M
}
ENTRY(Reset_Handler)
SECTIONS
{
  .text : {
    KEEP(*(.isr_vector))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(8);
  } > CODE
  .ARM.exidx : { *(.ARM.exidx*) } > CODE
  _data_load = LOADADDR(.data);
  .data : {
    _data_start = .;
    *(.data .data.*)
    . = ALIGN(8);
    _data_end = .;
  } > RAM AT > CODE
  .bss (NOLOAD) : {
    _bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    _bss_end = .;
  } > RAM
  _stack_top = ORIGIN(RAM) + LENGTH(RAM);
}
