/* The budget of the flight computer, enforced by the linker: 128 KiB of flash
   for code and constants, 32 KiB of RAM for data, bss and the stack (which
   takes what the rest leaves). QEMU's MPS2 AN500 has more at both
   addresses (its ITCM and DTCM). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 128K
  RAM   : ORIGIN = 0x20000000, LENGTH = 32K
}
