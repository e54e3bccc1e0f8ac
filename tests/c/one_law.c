/* One law of the C API, linked alone for the Cortex-M (tests/capi.rs
   measures each image's size): init with the defaults and one step.
   LAW is voltage, torque, joint_pid or computed_torque (-DLAW=...). */
#include <string.h>

#include "afsmc.h"

#define CAT3(a, b, c) a##b##c
#define CALL(law, f) CAT3(afsmc_, law, f)

#define voltage_P AfsmcVoltageParams
#define voltage_C AfsmcVoltage
#define voltage_I AfsmcVoltageInputs
#define voltage_O AfsmcVoltageOutputs
#define torque_P AfsmcTorqueParams
#define torque_C AfsmcTorque
#define torque_I AfsmcJointInputs
#define torque_O AfsmcTorqueOutputs
#define joint_pid_P AfsmcJointPidParams
#define joint_pid_C AfsmcJointPid
#define joint_pid_I AfsmcJointInputs
#define joint_pid_O AfsmcJointPidOutputs
#define computed_torque_P AfsmcComputedTorqueParams
#define computed_torque_C AfsmcComputedTorque
#define computed_torque_I AfsmcJointInputs
#define computed_torque_O AfsmcComputedTorqueOutputs
#define T(law, x) CAT3(law, _, x)

static T(LAW, C) controller;
volatile double sink;

int afsmc_one_law(void (*put)(const char *)) {
    (void)put;
    T(LAW, P) p;
    CALL(LAW, _params_default)(&p);
    if (CALL(LAW, _init)(&controller, &p, NULL) != AFSMC_STATUS_OK) return 1;
    T(LAW, I) in;
    memset(&in, 0, sizeof in);
    /* Away from the singular q = 0: the plant's default q0. */
    const double q0[3] = {0.05, 0.4270804751696978, -1.4607602683496184};
    memcpy(in.q, q0, sizeof q0);
    T(LAW, O) out;
    int s = CALL(LAW, _step)(&controller, 0.0, 1e-3, &in, &out, NULL);
    sink = out.saturated;
    return s;
}
