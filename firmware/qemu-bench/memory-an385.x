/* QEMU `mps2-an385` (Cortex-M3), for thumbv6m (Cortex-M0) images that need more RAM than the
   micro:bit's: ARMv6-M code runs unchanged on the M3. 4 MB SSRAM as code memory at 0, 4 MB
   SSRAM as data; 25 MHz. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
