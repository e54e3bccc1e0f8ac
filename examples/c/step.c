/* The paper's controller in a C control task: build with
   cc -Iinclude examples/c/step.c target/release/libafsmc_capi.a -ldl -lm -lpthread */
#include <stdio.h>
#include "afsmc.h"

int main(void) {
    AfsmcVoltageParams p;
    afsmc_voltage_params_default(&p);      /* the FMU's defaults */
    p.alpha[0] = 25.0;                     /* any parameter, by its FMU name */
    static AfsmcVoltage c;                 /* the controller's memory: yours, no heap */
    AfsmcError err;
    if (afsmc_voltage_init(&c, &p, &err) != AFSMC_STATUS_OK) {
        fprintf(stderr, "%s: %s\n", err.name, err.message);
        return 1;
    }
    AfsmcVoltageInputs in = {.X = {0.71, 0.0355, 0.2775}, .q = {0.05, 0.427, -1.461}};
    AfsmcVoltageOutputs out;               /* every 1 ms: measure, step, apply u */
    if (afsmc_voltage_step(&c, 0.0, 1e-3, &in, &out, &err) != AFSMC_STATUS_OK) return 1;
    printf("u = %.6f %.6f %.6f V\n", out.u[0], out.u[1], out.u[2]);
    return 0;
}
