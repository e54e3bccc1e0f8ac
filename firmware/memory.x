/* The MPS2 boards of QEMU (mps2-an500, Cortex-M7; mps2-an386, Cortex-M4F)
   both have SSRAM at 0x0, where QEMU loads the image and the vector table
   sits, and SRAM at 0x20000000. The lengths are those of a mid-range
   microcontroller, not of the boards: an image or a stack that outgrows
   them fails to link or is seen in the stack's high-water mark. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 1M
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}
