/* QEMU `mps2-an386` (Cortex-M4F): 4 MB SSRAM as code memory at 0, 4 MB SSRAM as data. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
