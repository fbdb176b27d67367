/* RP2040 (Raspberry Pi Pico): 2 MB QSPI flash with the 256-byte second-stage boot loader
   first, 264 KB SRAM (the 256 KB striped banks are used here). */
MEMORY {
    BOOT2 : ORIGIN = 0x10000000, LENGTH = 0x100
    FLASH : ORIGIN = 0x10000100, LENGTH = 2048K - 0x100
    RAM   : ORIGIN = 0x20000000, LENGTH = 256K
}

EXTERN(BOOT2_FIRMWARE)

SECTIONS {
    /* The boot loader must be the first 256 bytes of flash. */
    .boot2 ORIGIN(BOOT2) :
    {
        KEEP(*(.boot2));
    } > BOOT2
} INSERT BEFORE .text;
