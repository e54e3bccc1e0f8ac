/* A C program of the C API on a Cortex-M7 under QEMU (mps2-an500): the vector
   table, the reset handler (data copied, bss zeroed, the FPU on) and the
   lines written through semihosting, then a semihosting exit with main's
   answer. No CMSIS: the few registers and calls are written out here. */
#include <stdint.h>
#include <string.h>

/* The program's entry: recorded.c's by default, another with
   -DAFSMC_APP=name (one_law.c's). */
#ifndef AFSMC_APP
#define AFSMC_APP afsmc_recorded
#endif
int AFSMC_APP(void (*put)(const char *));

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);

/* Semihosting (Arm's "Semihosting for AArch32 and AArch64"): r0 the
   operation, r1 its argument, bkpt 0xab. */
static int semihost(int op, const void *arg) {
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static void put(const char *s) { semihost(0x04 /* SYS_WRITE0 */, s); }

static void exit_with(int code) {
    /* SYS_EXIT with ADP_Stopped_ApplicationExit; QEMU exits with the code
       in the extended form (SYS_EXIT_EXTENDED, 0x20). */
    uint32_t block[2] = {0x20026u, (uint32_t)code};
    semihost(0x20, block);
    for (;;) {
    }
}

void Reset_Handler(void) {
    memcpy(&_sdata, &_sidata, (size_t)((char *)&_edata - (char *)&_sdata));
    memset(&_sbss, 0, (size_t)((char *)&_ebss - (char *)&_sbss));
    /* CPACR: full access to CP10 and CP11, the FPU, before any FP code. */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm__ volatile("dsb\n isb" ::: "memory");
    exit_with(main());
}

void Fault_Handler(void) { exit_with(99); }

__attribute__((section(".isr_vector"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))&_estack, Reset_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler,           Fault_Handler, Fault_Handler, 0,
    0,                       0,             0,             Fault_Handler,
    Fault_Handler,           0,             Fault_Handler, Fault_Handler,
};

int main(void) { return AFSMC_APP(put); }
