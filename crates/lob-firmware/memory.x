/* QEMU mps2-an386 (Cortex-M4F): code in ZBT SSRAM1 at 0x0, data in SSRAM2/3 at 0x20000000
   (4 MB each on the emulated board). The lengths are the budget, not the board: a build
   that needs more than 256 KB of flash fails to link, and the stack (which holds the whole
   mission state) has the 64 KB of RAM less the static data; the firmware fails if its
   painted stack is used to the bottom. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   : ORIGIN = 0x20000000, LENGTH = 64K
}
