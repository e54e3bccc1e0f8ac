/* Every law of the C API on recorded inputs: the same inputs on every
   machine (an integer LCG scaled by exact powers of two, no libm), each
   output written as the bits of its doubles. Compiled for the host
   (host_main.c) and for a Cortex-M7 (cortex_m_main.c): tests/capi.rs
   checks that both print the same lines. */
#include <stdint.h>
#include <string.h>

#include "afsmc.h"
#include "recorded.h"

static uint32_t lcg = 12345u;

/* A number in [-scale, scale), exactly representable. */
static double noise(double scale) {
    lcg = lcg * 1664525u + 1013904223u;
    return scale * ((double)(int32_t)(lcg >> 8 << 8) / 2147483648.0);
}

static void hex(char *out, uint64_t v) {
    static const char digits[] = "0123456789abcdef";
    for (int k = 15; k >= 0; k--) {
        out[k] = digits[v & 15u];
        v >>= 4;
    }
}

/* Writes "<tag> <k> <hex>..." of `n` doubles and a status through `put`. */
static void line(void (*put)(const char *), char tag, int k, int status, const double *v, int n) {
    char buf[8 + 4 + 3 * 17 * 6 + 4];
    int at = 0;
    buf[at++] = tag;
    buf[at++] = ' ';
    buf[at++] = (char)('0' + k / 100 % 10);
    buf[at++] = (char)('0' + k / 10 % 10);
    buf[at++] = (char)('0' + k % 10);
    buf[at++] = ' ';
    buf[at++] = (char)('0' + status / 10 % 10);
    buf[at++] = (char)('0' + status % 10);
    for (int i = 0; i < n; i++) {
        uint64_t b;
        memcpy(&b, &v[i], sizeof b);
        buf[at++] = ' ';
        hex(buf + at, b);
        at += 16;
    }
    buf[at++] = '\n';
    buf[at] = 0;
    put(buf);
}

int afsmc_recorded(void (*put)(const char *)) {
    const double h = 1e-3;
    static AfsmcVoltage voltage;
    static AfsmcTorque torque;
    static AfsmcJointPid pid;
    static AfsmcComputedTorque ct;
    AfsmcError err;

    AfsmcVoltageParams vp;
    afsmc_voltage_params_default(&vp);
    if (afsmc_voltage_init(&voltage, &vp, &err) != AFSMC_STATUS_OK) return 1;
    AfsmcTorqueParams tp;
    afsmc_torque_params_default(&tp);
    if (afsmc_torque_init(&torque, &tp, &err) != AFSMC_STATUS_OK) return 1;
    AfsmcJointPidParams pp;
    afsmc_joint_pid_params_default(&pp);
    if (afsmc_joint_pid_init(&pid, &pp, &err) != AFSMC_STATUS_OK) return 1;
    AfsmcComputedTorqueParams cp;
    afsmc_computed_torque_params_default(&cp);
    if (afsmc_computed_torque_init(&ct, &cp, &err) != AFSMC_STATUS_OK) return 1;

    /* Around the plant's default initial configuration: q0 and X(q0)
       (afsmc::physics::default_q0, default_x0, as shortest decimals). */
    const double q0[3] = {0.05, 0.4270804751696978, -1.4607602683496184};
    const double x0[3] = {0.7100313465239738, 0.03553118158024382, 0.27751383699756144};
    AfsmcVoltageOutputs vo;
    AfsmcTorqueOutputs to;
    AfsmcJointPidOutputs po;
    AfsmcComputedTorqueOutputs co;
    AfsmcVoltageInputs vin;
    memset(&vin, 0, sizeof vin);
    AfsmcJointInputs jin;
    memset(&jin, 0, sizeof jin);
    for (int k = 0; k < RECORDED_STEPS; k++) {
        double t = (double)k * h;
        for (int i = 0; i < 3; i++) {
            jin.q[i] = q0[i] + noise(0x1p-9);
            jin.qd[i] = noise(0x1p-5);
            vin.q[i] = jin.q[i];
            vin.X[i] = x0[i] + noise(0x1p-9);
            vin.I[i] = noise(0x1p-4);
        }
        int s = afsmc_voltage_step(&voltage, t, h, &vin, &vo, &err);
        line(put, 'v', k, s, vo.u, 3);
        s = afsmc_torque_step(&torque, t, h, &jin, &to, &err);
        line(put, 't', k, s, to.tau, 3);
        s = afsmc_joint_pid_step(&pid, t, h, &jin, &po, &err);
        line(put, 'p', k, s, po.u, 3);
        s = afsmc_computed_torque_step(&ct, t, h, &jin, &co, &err);
        line(put, 'c', k, s, co.tau, 3);
    }
    double state[AFSMC_VOLTAGE_STATE_LEN];
    int s = afsmc_voltage_save(&voltage, state, AFSMC_VOLTAGE_STATE_LEN);
    line(put, 's', 0, s, state, 6);
    return 0;
}
